#include "tools/report_command.h"

#include <fstream>
#include <iterator>
#include <ostream>

#include "tools/cli_support.h"
#include "tools/html_report.h"
#include "tools/scene_svg.h"

namespace smacfit {

void add_figure_outputs(const nlohmann::json& result, const std::string& svg_path,
                        const std::string& html_path, OutputFiles* outputs) {
  if (svg_path.empty() && html_path.empty()) return;
  outputs->check_json(result, "the result drawn");
  if (!svg_path.empty()) outputs->add(svg_path, scene_svg(result));
  if (!html_path.empty()) outputs->add(html_path, html_report(result));
}

int run_report_command(const ReportCommandOptions& options, std::ostream& out, std::ostream& err) {
  const std::string& path = options.result_path;
  if (options.html_path.empty() && options.svg_path.empty()) {
    err << "smacfit report: nothing to do; give --html OUT.html and/or --svg OUT.svg\n";
    return kExitBadInput;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    err << path << ": cannot open the result file; nothing was written\n";
    return kExitBadInput;
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  nlohmann::json result;
  try {
    result = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    err << path << ": not a JSON result: " << e.what() << "; nothing was written\n";
    return kExitBadInput;
  }
  if (!result.is_object() || result.value("format", std::string()) != "smacfit-result/1") {
    err << path << ": not a smacfit result (format smacfit-result/1); nothing was written\n";
    return kExitBadInput;
  }
  const std::string command = result.value("command", std::string());
  if (command != "simulate" && command != "fit") {
    err << path << ": a `" << command
        << "` result has no scene to draw; `smacfit report` redraws the --json of `simulate` or "
           "`fit`; nothing was written\n";
    return kExitBadInput;
  }
  if (!result.contains("scene") || !result["scene"].is_object()) {
    err << path
        << ": the result carries no report data (`scene`, `history`, `outlines`); it was "
           "written by an older smacfit: re-run `smacfit "
        << command << "` with --json; nothing was written\n";
    return kExitBadInput;
  }
  OutputFiles outputs;
  add_figure_outputs(result, options.svg_path, options.html_path, &outputs);
  std::string written;
  if (!options.svg_path.empty()) written += "wrote " + options.svg_path + '\n';
  if (!options.html_path.empty()) written += "wrote " + options.html_path + '\n';
  outputs.set_stdout(written);
  return outputs.commit(out, err);
}

}  // namespace smacfit
