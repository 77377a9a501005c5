# tools: the rooms on top of the engine and the fitter, each its own library, one way
# (tools/README.md):  case (reading a case file) <- report (results as JSON, text, Markdown,
# HTML, SVG, CSV) <- cli (the `smacfit` commands). tools/python builds on all three.
find_package(OpenSSL REQUIRED)
add_subdirectory(case)
add_subdirectory(report)
add_subdirectory(cli)
