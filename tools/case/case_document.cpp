#include "tools/case/case_document.h"

#include <yaml.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <optional>
#include <utility>

#include "core/limits.h"
#include "tools/case/input_text.h"

namespace smacfit {

// ---- The document ---------------------------------------------------------------------------

bool DocumentNode::IsNull() const {
  return document_ == nullptr || document_->items_[index_].kind == CaseDocument::Kind::Null;
}

bool DocumentNode::IsScalar() const {
  return document_ != nullptr && document_->items_[index_].kind == CaseDocument::Kind::Scalar;
}

bool DocumentNode::IsSequence() const {
  return document_ != nullptr && document_->items_[index_].kind == CaseDocument::Kind::Sequence;
}

bool DocumentNode::IsMap() const {
  return document_ != nullptr && document_->items_[index_].kind == CaseDocument::Kind::Map;
}

std::string DocumentNode::Scalar() const {
  if (!IsScalar()) return "";
  const CaseDocument::Item& item = document_->items_[index_];
  return document_->text_.substr(item.first, item.count);
}

DocumentMark DocumentNode::Mark() const {
  if (document_ == nullptr) return {};
  const CaseDocument::Item& item = document_->items_[index_];
  return {item.line, item.column};
}

std::size_t DocumentNode::size() const {
  if (!IsSequence() && !IsMap()) return 0;
  const CaseDocument::Item& item = document_->items_[index_];
  if (item.kind == CaseDocument::Kind::Sequence && item.count == limits::kMaxListLength) {
    if (const auto written = document_->written_.find(index_);
        written != document_->written_.end()) {
      return written->second;
    }
  }
  return item.count;
}

DocumentNode DocumentNode::operator[](std::size_t item_index) const {
  if (!IsSequence()) return {};
  const CaseDocument::Item& item = document_->items_[index_];
  if (item_index >= item.count) return {};
  return {document_, document_->children_[item.first + item_index]};
}

DocumentNode::Entry DocumentNode::entry(std::size_t index) const {
  const CaseDocument::Item& item = document_->items_[index_];
  const std::size_t at = item.first + 2 * index;
  return DocumentEntry{DocumentNode(document_, document_->children_[at]),
                       DocumentNode(document_, document_->children_[at + 1])};
}

DocumentNode DocumentNode::find(std::string_view key) const {
  for (const Entry& key_value : *this) {
    if (key_value.first.IsScalar() && key_value.first.Scalar() == key) return key_value.second;
  }
  return {};
}

DocumentNode CaseDocument::root() const {
  if (!has_root_) return {};
  return {this, root_};
}

namespace {

// The mark of a value, or of where it belongs when it is empty (as the reader locates it).
DocumentMark value_mark(const DocumentNode& node, DocumentMark fallback) {
  if (node.IsNull() || node.Mark().is_null()) return fallback;
  return node.Mark();
}

}  // namespace

std::optional<std::pair<DocumentNode::Entry, std::size_t>> CaseDocument::longest_key(
    const DocumentNode& map, std::string_view path) const {
  const Item& item = items_[map.index_];
  // Where a key may end in `path`: its end, or before a '.' or a '['.
  const auto ends_key = [&path](std::size_t length) {
    return length == path.size() || path[length] == '.' || path[length] == '[';
  };
  if (item.count <= kIndexedEntries) {
    std::optional<std::pair<DocumentNode::Entry, std::size_t>> best;
    for (std::size_t e = 0; e < item.count; ++e) {
      const DocumentNode::Entry key_value = map.entry(e);
      if (!key_value.first.IsScalar()) continue;
      const Item& key = items_[key_value.first.index_];
      const std::string_view text = std::string_view(text_).substr(key.first, key.count);
      if (!path.starts_with(text) || (best && best->second >= text.size())) continue;
      if (!ends_key(text.size())) continue;
      best = std::pair(key_value, text.size());
    }
    return best;
  }
  std::lock_guard<std::mutex> lock(key_indices_mutex_);
  auto [index, is_new] = key_indices_.try_emplace(map.index_);
  if (is_new) {
    for (std::size_t e = 0; e < item.count; ++e) {
      const std::uint32_t key_node = children_[item.first + 2 * e];
      const Item& key = items_[key_node];
      if (key.kind != Kind::Scalar) continue;
      index->second.try_emplace(std::string_view(text_).substr(key.first, key.count),
                                static_cast<std::uint32_t>(e));
    }
  }
  // The longest first: a key may hold a '.' ("a.b" before "a").
  for (std::size_t length = path.size() + 1; length-- > 0;) {
    if (!ends_key(length)) continue;
    const auto found = index->second.find(path.substr(0, length));
    if (found != index->second.end()) return std::pair(map.entry(found->second), length);
  }
  return std::nullopt;
}

DocumentMark CaseDocument::locate(std::string_view path) const {
  DocumentNode node;
  DocumentMark mark{};
  walk(path, &node, &mark);
  return mark;
}

DocumentNode CaseDocument::find(std::string_view path) const {
  DocumentNode node;
  DocumentMark mark{};
  return walk(path, &node, &mark) ? node : DocumentNode{};
}

bool CaseDocument::walk(std::string_view path, DocumentNode* deepest, DocumentMark* at_mark) const {
  DocumentNode node = root();
  if (!node.IsDefined()) return false;
  DocumentMark mark = value_mark(node, DocumentMark{0, 0});
  std::size_t at = 0;
  while (at < path.size()) {
    if (node.IsSequence() && path[at] == '[') {
      const std::size_t close = path.find(']', at);
      if (close == std::string_view::npos) break;
      std::size_t index = 0;
      for (std::size_t i = at + 1; i < close; ++i) index = index * 10 + (path[i] - '0');
      const DocumentNode item = node[index];
      if (!item.IsDefined()) break;
      mark = value_mark(item, mark);
      node = item;
      at = close + 1;
    } else if (node.IsMap()) {
      if (at > 0 && path[at] == '.') ++at;
      const auto found = longest_key(node, path.substr(at));
      if (!found) break;
      mark = value_mark(found->first.second, found->first.first.Mark());
      node = found->first.second;
      at += found->second;
    } else {
      break;
    }
  }
  *deepest = node;
  *at_mark = mark;
  return at >= path.size();
}

// ---- Building it from the parser's events ---------------------------------------------------

namespace {

constexpr std::string_view kControlAdvice =
    "; the text of a case may hold no control characters (only tab and line feed, in values)";

bool is_control(std::uint32_t code_point) {
  return code_point < 0x20 || (code_point >= 0x7F && code_point <= 0x9F);
}

std::string code_point_name(std::uint32_t code_point) {
  char name[16];
  std::snprintf(name, sizeof name, "U+%04X", static_cast<unsigned>(code_point));
  return name;
}

// The code point at text[i] of valid UTF-8, and its length in bytes.
std::uint32_t decode(std::string_view text, std::size_t i, std::size_t* length) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[i + k]); };
  const unsigned char lead = byte(0);
  if (lead < 0x80) {
    *length = 1;
    return lead;
  }
  if (lead < 0xE0) {
    *length = 2;
    return ((lead & 0x1Fu) << 6) | (byte(1) & 0x3Fu);
  }
  if (lead < 0xF0) {
    *length = 3;
    return ((lead & 0x0Fu) << 12) | ((byte(1) & 0x3Fu) << 6) | (byte(2) & 0x3Fu);
  }
  *length = 4;
  return ((lead & 0x07u) << 18) | ((byte(1) & 0x3Fu) << 12) | ((byte(2) & 0x3Fu) << 6) |
         (byte(3) & 0x3Fu);
}

bool has_bom(std::string_view text) { return text.starts_with("\xEF\xBB\xBF"); }

// A line break as libyaml counts lines: LF, CR not before LF, and U+2028, U+2029 (a lone CR,
// NEL and the others are refused as control characters before they matter).
bool breaks_line(std::string_view text, std::size_t i, std::uint32_t code_point) {
  if (code_point == '\r') return i + 1 >= text.size() || text[i + 1] != '\n';
  return code_point == '\n' || code_point == 0x2028 || code_point == 0x2029;
}

// A control character written as such in the text (not as an escape).
struct RawControl {
  int line = 0;           // 0-based
  int column = 0;         // 0-based, in bytes
  std::size_t index = 0;  // in characters from the start, as libyaml counts (no BOM)
  std::uint32_t code_point = 0;
  bool attributed = false;  // reported for the scalar that holds it
};

// The first `kept` raw control characters of the text; `count` counts them all.
std::vector<RawControl> raw_controls(std::string_view text, std::size_t kept, std::size_t* count) {
  std::vector<RawControl> found;
  *count = 0;
  int line = 0;
  std::size_t line_start = has_bom(text) ? 3 : 0;
  std::size_t index = 0;
  for (std::size_t i = line_start; i < text.size(); ++index) {
    std::size_t length = 1;
    const std::uint32_t code_point = decode(text, i, &length);
    if (is_control(code_point) && code_point != '\t' && code_point != '\n' && code_point != '\r') {
      if (++*count <= kept) {
        found.push_back({line, static_cast<int>(i - line_start), index, code_point});
      }
    }
    i += length;
    if (breaks_line(text, i - length, code_point)) {
      ++line;
      line_start = i;
    }
  }
  return found;
}

// The text libyaml reads: each raw control character (which it would refuse without saying
// where, see raw_controls) replaced by U+FFFD, one character as well, so that every mark
// stays where it was in characters.
std::string with_placeholders(std::string_view text, const std::vector<RawControl>& controls) {
  std::string parsed;
  parsed.reserve(text.size() + 2 * controls.size());
  int line = 0;
  std::size_t line_start = has_bom(text) ? 3 : 0;
  auto next = controls.begin();
  for (std::size_t i = 0; i < text.size();) {
    std::size_t length = 1;
    const std::uint32_t code_point = decode(text, i, &length);
    if (next != controls.end() && next->line == line &&
        next->column == static_cast<int>(i - line_start)) {
      parsed += "\xEF\xBF\xBD";
      ++next;
    } else {
      parsed.append(text.substr(i, length));
    }
    i += length;
    if (breaks_line(text, i - length, code_point)) {
      ++line;
      line_start = i;
    }
  }
  return parsed;
}

// libyaml counts columns in characters; the reader's messages count bytes (as yaml-cpp, which
// it used before, did). A cursor moving forward through the text converts, in one pass for
// the marks of the events, which come in the order of the text.
class ByteColumns {
 public:
  explicit ByteColumns(std::string_view text) : text_(text) { restart(); }

  DocumentMark mark(const yaml_mark_t& mark) {
    if (mark.index < index_) restart();
    while (index_ < mark.index && offset_ < text_.size()) {
      std::size_t length = 1;
      const std::uint32_t code_point = decode(text_, offset_, &length);
      offset_ += length;
      ++index_;
      if (breaks_line(text_, offset_ - length, code_point)) line_start_ = offset_;
    }
    return {static_cast<int>(mark.line), static_cast<int>(offset_ - line_start_)};
  }

 private:
  void restart() {
    offset_ = line_start_ = has_bom(text_) ? 3 : 0;
    index_ = 0;
  }

  std::string_view text_;
  std::size_t offset_ = 0;      // bytes
  std::size_t line_start_ = 0;  // bytes
  std::size_t index_ = 0;       // characters
};

bool is_null_word(std::string_view text) {
  return text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL";
}

// The first control character of a scalar's text other than those `allowed`.
std::optional<std::uint32_t> escaped_control(std::string_view text, bool tab_and_newline) {
  for (std::size_t i = 0; i < text.size();) {
    std::size_t length = 1;
    const std::uint32_t code_point = decode(text, i, &length);
    i += length;
    if (!is_control(code_point)) continue;
    if (tab_and_newline && (code_point == '\t' || code_point == '\n')) continue;
    return code_point;
  }
  return std::nullopt;
}

// A part of a field path: a key, with any control character shown as '?' (it is reported on
// its own; a path must not carry it to the terminal).
std::string path_key(std::string_view key) {
  std::string shown(key);
  for (char& c : shown) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7F) c = '?';
  }
  return shown;
}

// Thrown to stop the parser: the problem is already reported.
struct StopReading {};

// An event of the parser, freed however its handling ends.
struct ParserEvent {
  ParserEvent() { std::memset(&event, 0, sizeof event); }
  ParserEvent(const ParserEvent&) = delete;
  ParserEvent& operator=(const ParserEvent&) = delete;
  ~ParserEvent() { yaml_event_delete(&event); }
  yaml_event_t event;
};

}  // namespace

class DocumentBuilder {
 public:
  // `text` as written: the marks' columns count its bytes.
  DocumentBuilder(std::string_view text, std::vector<RawControl>& controls,
                  const std::function<void(DocumentProblem)>& report)
      : columns_(text), controls_(controls), report_(report) {
    document_->text_.reserve(text.size());  // the scalars' text is never longer than the file
  }

  // False after a problem that stopped the parser.
  bool build(yaml_parser_t& parser) {
    try {
      while (true) {
        ParserEvent event;
        if (!yaml_parser_parse(&parser, &event.event)) {
          report_parser_error(parser);
          return false;
        }
        if (event.event.type == YAML_STREAM_END_EVENT) return true;  // no document at all
        if (!handle(event.event)) break;
      }
    } catch (const StopReading&) {
      return false;
    }
    return rest_is_yaml(parser);
  }

  std::shared_ptr<CaseDocument> take() { return std::move(document_); }

 private:
  struct Frame {
    std::uint32_t node = 0;
    bool kept = false;  // the collection is in the document
    bool is_map = false;
    std::size_t pending_start = 0;  // its children so far: pending_[pending_start...]
    std::size_t children = 0;       // started (a map's keys and values each count)
    std::string key;                // the key of the value being read, for its path
    bool key_is_name = false;       // the key is a scalar (a path part)
    bool key_is_merge = false;      // the key is `<<`
  };
  // Where the node being read goes.
  struct Slot {
    bool kept = false;
    bool is_key = false;
    bool merge_value = false;  // the value of a `<<` key
  };
  struct Anchor {
    std::uint32_t node = 0;
    bool kept = false;
    bool collection = false;
  };
  static constexpr std::uint32_t kNone = 0xFFFFFFFF;

  // True while the document goes on.
  bool handle(const yaml_event_t& event) {
    switch (event.type) {
      case YAML_DOCUMENT_END_EVENT:
      case YAML_STREAM_END_EVENT:
        return false;  // the first document only, as yaml-cpp's Load read it
      case YAML_SCALAR_EVENT:
        on_scalar(event);
        break;
      case YAML_ALIAS_EVENT:
        on_alias(event);
        break;
      case YAML_SEQUENCE_START_EVENT:
        on_collection_start(event, false, event.data.sequence_start.tag,
                            event.data.sequence_start.anchor);
        break;
      case YAML_MAPPING_START_EVENT:
        on_collection_start(event, true, event.data.mapping_start.tag,
                            event.data.mapping_start.anchor);
        break;
      case YAML_SEQUENCE_END_EVENT:
      case YAML_MAPPING_END_EVENT:
        on_collection_end();
        break;
      default:
        break;
    }
    return true;
  }

  Slot begin_child() {
    if (frames_.empty()) return {true, false, false};
    Frame& parent = frames_.back();
    Slot slot;
    slot.is_key = parent.is_map && parent.children % 2 == 0;
    slot.merge_value = parent.is_map && !slot.is_key && parent.key_is_merge;
    slot.kept = parent.kept && (parent.is_map || parent.children < limits::kMaxListLength);
    ++parent.children;
    return slot;
  }

  void attach(const Slot& slot, std::uint32_t node) {
    if (!slot.kept || node == kNone) return;
    if (frames_.empty()) {
      document_->has_root_ = true;
      document_->root_ = node;
    } else {
      pending_.push_back(node);
    }
  }

  void set_key(const Slot& slot, std::string key, bool is_name, bool is_merge) {
    if (!slot.is_key) return;
    Frame& parent = frames_.back();
    parent.key = std::move(key);
    parent.key_is_name = is_name;
    parent.key_is_merge = is_merge;
  }

  std::uint32_t add_item(CaseDocument::Kind kind, DocumentMark mark, std::string_view text = {}) {
    CaseDocument::Item item;
    item.line = mark.line;
    item.column = mark.column;
    item.kind = kind;
    if (kind == CaseDocument::Kind::Scalar) {
      item.first = static_cast<std::uint32_t>(document_->text_.size());
      item.count = static_cast<std::uint32_t>(text.size());
      document_->text_.append(text);
    }
    document_->items_.push_back(item);
    return static_cast<std::uint32_t>(document_->items_.size() - 1);
  }

  void remember_anchor(const yaml_char_t* anchor, std::uint32_t node, bool kept, bool collection) {
    if (anchor == nullptr) return;
    anchors_[reinterpret_cast<const char*>(anchor)] = Anchor{node, kept, collection};
  }

  // The path of the node being read (its key's map for a key), as the reader names fields.
  std::string current_path() const {
    std::string path;
    for (const Frame& frame : frames_) {
      const std::size_t child = frame.children - 1;
      if (!frame.is_map) {
        path += "[" + std::to_string(child) + "]";
        continue;
      }
      if (child % 2 == 0 || !frame.key_is_name) break;  // a key: at its map
      path += (path.empty() ? "" : ".") + frame.key;
    }
    return path;
  }

  void report(DocumentMark mark, std::string field, std::string message) {
    report_(DocumentProblem{mark, std::move(field), std::move(message)});
  }

  void check_tag(const yaml_char_t* tag, DocumentMark mark) {
    if (tag == nullptr) return;
    const std::string name(reinterpret_cast<const char*>(tag));
    if (name == "!") return;  // the non-specific tag: the plain value
    const std::string shown =
        name.starts_with("tag:yaml.org,2002:") ? "!!" + name.substr(18) : name;
    report(mark, current_path(),
           "YAML tag '" + path_key(shown) + "' is not accepted; write the plain value");
  }

  void check_controls(const yaml_event_t& event, std::string_view text, const Slot& slot,
                      DocumentMark mark) {
    const std::string noun = slot.is_key ? "a key contains" : "contains";
    // Written as such: reported where it is.
    auto raw = std::lower_bound(
        controls_.begin(), controls_.end(), event.start_mark.index,
        [](const RawControl& control, std::size_t index) { return control.index < index; });
    if (raw != controls_.end() && raw->index < event.end_mark.index) {
      report({raw->line, raw->column}, current_path(),
             noun + " the control character " + code_point_name(raw->code_point) +
                 std::string(kControlAdvice));
      for (; raw != controls_.end() && raw->index < event.end_mark.index; ++raw) {
        raw->attributed = true;
      }
      return;
    }
    if (const auto code_point = escaped_control(text, !slot.is_key)) {
      report(mark, current_path(),
             noun + " the control character " + code_point_name(*code_point) +
                 std::string(kControlAdvice));
    }
  }

  void on_scalar(const yaml_event_t& event) {
    const Slot slot = begin_child();
    const DocumentMark mark = columns_.mark(event.start_mark);
    const auto& scalar = event.data.scalar;
    const std::string_view text(reinterpret_cast<const char*>(scalar.value), scalar.length);
    const bool plain = scalar.style == YAML_PLAIN_SCALAR_STYLE && scalar.tag == nullptr;
    check_tag(scalar.tag, mark);
    check_controls(event, text, slot, mark);
    const bool merge = slot.is_key && plain && text == "<<";
    set_key(slot, path_key(text), true, merge);
    if (merge) {
      const std::string map_path = current_path();
      report(mark, (map_path.empty() ? "" : map_path + ".") + "<<",
             "merge keys (<<) are not supported; write the fields out");
    }
    const CaseDocument::Kind kind =
        plain && is_null_word(text) ? CaseDocument::Kind::Null : CaseDocument::Kind::Scalar;
    const std::uint32_t node = slot.kept ? add_item(kind, mark, text) : kNone;
    remember_anchor(scalar.anchor, node, slot.kept, false);
    attach(slot, node);
  }

  void on_alias(const yaml_event_t& event) {
    const Slot slot = begin_child();
    const DocumentMark mark = columns_.mark(event.start_mark);
    const std::string name(reinterpret_cast<const char*>(event.data.alias.anchor));
    const auto anchor = anchors_.find(name);
    if (anchor == anchors_.end()) {
      report(
          mark, "",
          "YAML syntax error: the alias *" + name + " names no anchor (&" + name + ") before it");
      throw StopReading{};
    }
    std::uint32_t node = kNone;
    if (anchor->second.collection) {
      // Never expanded: a list reused through aliases could make billions of values.
      if (!slot.merge_value) {
        report(mark, current_path(),
               "a list or map repeated through a YAML alias (*name); write it out");
      }
    } else if (anchor->second.kept) {
      node = anchor->second.node;  // the scalar itself, as yaml-cpp shared it
    }
    if (slot.kept && node == kNone) node = add_item(CaseDocument::Kind::Null, mark);
    const DocumentNode aliased =
        node == kNone ? DocumentNode() : DocumentNode(document_.get(), node);
    set_key(slot, path_key(aliased.Scalar()), aliased.IsScalar(), false);
    attach(slot, node);
  }

  void on_collection_start(const yaml_event_t& event, bool is_map, const yaml_char_t* tag,
                           const yaml_char_t* anchor) {
    const Slot slot = begin_child();
    const DocumentMark mark = columns_.mark(event.start_mark);
    if (frames_.size() >= limits::kMaxNesting) {
      report(mark, current_path(),
             "lists and maps nested more than " + std::to_string(limits::kMaxNesting) +
                 " deep; a case needs far fewer");
      throw StopReading{};
    }
    check_tag(tag, mark);
    set_key(slot, "", false, false);
    const std::uint32_t node =
        slot.kept ? add_item(is_map ? CaseDocument::Kind::Map : CaseDocument::Kind::Sequence, mark)
                  : kNone;
    remember_anchor(anchor, node, slot.kept, true);
    attach(slot, node);
    Frame frame;
    frame.node = node;
    frame.kept = slot.kept;
    frame.is_map = is_map;
    frame.pending_start = pending_.size();
    frames_.push_back(std::move(frame));
  }

  void on_collection_end() {
    const Frame frame = std::move(frames_.back());
    frames_.pop_back();
    if (!frame.kept) return;
    CaseDocument::Item& item = document_->items_[frame.node];
    item.first = static_cast<std::uint32_t>(document_->children_.size());
    const std::size_t kept = pending_.size() - frame.pending_start;
    for (std::size_t i = frame.pending_start; i < pending_.size(); ++i) {
      document_->children_.push_back(pending_[i]);
    }
    item.count = static_cast<std::uint32_t>(frame.is_map ? kept / 2 : kept);
    if (!frame.is_map && frame.children > kept) document_->written_[frame.node] = frame.children;
    pending_.resize(frame.pending_start);
  }

  // Only the first document is read (yaml-cpp's Load, which the reader was written against,
  // stopped there and never looked further); what follows must still be YAML: more documents,
  // each begun with `---`, parsed and not read (nested at most limits::kMaxNesting deep, as
  // the first), comments and blank lines. Anything else, a JSON case followed by garbage or text
  // after a `...` line, is refused where it starts: the file is not what it seems.
  bool rest_is_yaml(yaml_parser_t& parser) {
    std::size_t depth = 0;
    while (true) {
      ParserEvent event;
      if (!yaml_parser_parse(&parser, &event.event)) {
        report_parser_error(parser,
                            " after the case's document (the first of the file, which is "
                            "read; what follows may only be more YAML documents, each "
                            "begun with ---)");
        return false;
      }
      const yaml_event_type_t type = event.event.type;
      // After the stream's end libyaml gives no event (YAML_NO_EVENT) for ever.
      if (type == YAML_STREAM_END_EVENT || type == YAML_NO_EVENT) return true;
      if (type == YAML_SEQUENCE_START_EVENT || type == YAML_MAPPING_START_EVENT) ++depth;
      if (type == YAML_SEQUENCE_END_EVENT || type == YAML_MAPPING_END_EVENT) --depth;
      if (depth > limits::kMaxNesting) {
        report(columns_.mark(event.event.start_mark), "",
               "lists and maps nested more than " + std::to_string(limits::kMaxNesting) +
                   " deep in a document after the case's; a case needs far fewer");
        return false;
      }
    }
  }

  // `where` follows the parser's problem in the message ("" in the case's own document).
  void report_parser_error(const yaml_parser_t& parser, std::string_view where = "") {
    if (parser.error == YAML_MEMORY_ERROR) {
      report({0, 0}, "", "cannot read YAML: out of memory");
      return;
    }
    std::string message = "YAML syntax error: ";
    message += parser.problem != nullptr ? parser.problem : "unreadable text";
    message += where;
    const bool has_mark = parser.error == YAML_SCANNER_ERROR || parser.error == YAML_PARSER_ERROR;
    if (parser.context != nullptr) {
      const DocumentMark context = columns_.mark(parser.context_mark);
      message += " (" + std::string(parser.context) + " at line " +
                 std::to_string(context.line + 1) + ", column " +
                 std::to_string(context.column + 1) + ")";
    }
    report(has_mark ? columns_.mark(parser.problem_mark) : DocumentMark{0, 0}, "", message);
  }

  std::shared_ptr<CaseDocument> document_ = std::make_shared<CaseDocument>();
  ByteColumns columns_;
  std::vector<RawControl>& controls_;
  const std::function<void(DocumentProblem)>& report_;
  std::vector<Frame> frames_;
  std::vector<std::uint32_t> pending_;  // the children of the open collections, in order
  std::unordered_map<std::string, Anchor> anchors_;
};

std::shared_ptr<const CaseDocument> read_document(
    const std::string& text, const std::function<void(DocumentProblem)>& report) {
  // More control characters than a listing holds (limits::kMaxProblems): no text of a case, but
  // a binary file or a stream of them. Refused at the first before parsing, counted: placing and
  // parsing each of 16 MiB of them took 630 MB (38 bytes per byte) to say the same.
  std::size_t control_count = 0;
  std::vector<RawControl> controls = raw_controls(text, limits::kMaxProblems, &control_count);
  if (control_count > controls.size()) {
    const RawControl& first = controls.front();
    report({{first.line, first.column},
            "",
            "the control character " + code_point_name(first.code_point) + ", and " +
                grouped_digits(control_count - 1) +
                " more: no text of a case may hold one (only tab and line feed, in values); "
                "the file is not read further"});
    return nullptr;
  }
  const std::string placeholders = controls.empty() ? "" : with_placeholders(text, controls);
  const std::string& parsed = controls.empty() ? text : placeholders;
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) {
    report({{0, 0}, "", "cannot read YAML: out of memory"});
    return nullptr;
  }
  yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(parsed.data()),
                               parsed.size());
  DocumentBuilder builder(text, controls, report);
  const bool built = builder.build(parser);
  yaml_parser_delete(&parser);
  // Control characters outside any scalar (in a comment, between values): where they are.
  for (const RawControl& control : controls) {
    if (control.attributed) continue;
    report({{control.line, control.column},
            "",
            "the control character " + code_point_name(control.code_point) +
                " is not accepted anywhere in a case file"});
  }
  if (!built) return nullptr;
  return builder.take();
}

}  // namespace smacfit
