// A case file's YAML (or JSON) as a compact tree, built from libyaml's parser events: about 28
// bytes per value and a byte per byte of text, so that reading a case costs memory and time in
// proportion to its size (tests/robustness.md, "The cost of reading a case"). While it is built,
// what the case format refuses although YAML accepts it is reported with its location and field
// (cases/case-format.md, "Limits"): explicit tags, a list or map repeated through an alias,
// merge keys (`<<`), control characters, nesting deeper than limits::kMaxNesting; a list keeps
// at most limits::kMaxListLength items (the others are counted, not kept).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

namespace smacfit {

// A position in the text, 0-based; the column counts bytes. Line -1: none.
struct DocumentMark {
  int line = -1;
  int column = -1;
  bool is_null() const { return line < 0; }
};

class CaseDocument;

// A value of a CaseDocument: a cheap handle. The names are those of yaml-cpp's YAML::Node,
// which the reader was written against. Default-constructed (or looked up and absent): not
// defined, and null.
class DocumentNode {
 public:
  DocumentNode() = default;
  DocumentNode(const CaseDocument* document, std::uint32_t index)
      : document_(document), index_(index) {}

  bool IsDefined() const { return document_ != nullptr; }
  bool IsNull() const;  // an empty value, `~` or `null` (and an undefined node)
  bool IsScalar() const;
  bool IsSequence() const;
  bool IsMap() const;
  std::string Scalar() const;  // the text of a scalar; empty for anything else
  DocumentMark Mark() const;   // where the value starts; none for an undefined node
  // Items of a list as written (those past limits::kMaxListLength are counted, not kept);
  // entries of a map; 0 for anything else.
  std::size_t size() const;
  DocumentNode operator[](std::size_t item) const;  // undefined when not kept
  DocumentNode find(std::string_view key) const;    // the value of a map's key, or undefined

  using Entry = struct DocumentEntry;
  class Iterator;
  // The entries of a map, in the order written.
  Iterator begin() const;
  Iterator end() const;
  Entry entry(std::size_t index) const;

 private:
  friend class CaseDocument;
  const CaseDocument* document_ = nullptr;
  std::uint32_t index_ = 0;
};

struct DocumentEntry {
  DocumentNode first;   // the key
  DocumentNode second;  // its value
};

class DocumentNode::Iterator {
 public:
  Iterator(const DocumentNode* map, std::size_t entry) : map_(map), entry_(entry) {}
  DocumentEntry operator*() const { return map_->entry(entry_); }
  Iterator& operator++() {
    ++entry_;
    return *this;
  }
  bool operator!=(const Iterator& other) const { return entry_ != other.entry_; }

 private:
  const DocumentNode* map_;
  std::size_t entry_;
};

inline DocumentNode::Iterator DocumentNode::begin() const { return Iterator(this, 0); }
inline DocumentNode::Iterator DocumentNode::end() const {
  return Iterator(this, IsMap() ? size() : 0);
}

// An array in blocks of fixed size: growing never copies what it holds (a vector's doubling
// would hold three times its contents for a moment).
template <typename T>
class BlockArray {
 public:
  void push_back(const T& value) {
    if (size_ % kBlock == 0) blocks_.push_back(std::make_unique<T[]>(kBlock));
    blocks_.back()[size_ % kBlock] = value;
    ++size_;
  }
  const T& operator[](std::size_t index) const { return blocks_[index / kBlock][index % kBlock]; }
  T& operator[](std::size_t index) { return blocks_[index / kBlock][index % kBlock]; }
  std::size_t size() const { return size_; }

 private:
  static constexpr std::size_t kBlock = 1024;
  std::vector<std::unique_ptr<T[]>> blocks_;
  std::size_t size_ = 0;
};

class CaseDocument {
 public:
  DocumentNode root() const;  // undefined when the text holds no document

  // Where the value at `path` ("vehicles[0].mass", as the reader names fields) is, or the
  // deepest part of the path the document has; none when not even the root is.
  DocumentMark locate(std::string_view path) const;
  // The value at exactly `path`; undefined when the document does not have it.
  DocumentNode find(std::string_view path) const;

 private:
  // Follows `path` as far as the document has it: the deepest node and its mark; true when the
  // whole path was found.
  bool walk(std::string_view path, DocumentNode* deepest, DocumentMark* mark) const;
  // The entry of `map` whose key is the longest that `path` starts with, followed by the end,
  // '.' or '[' (a key may hold a '.'), the first of equal keys; and that key's length.
  std::optional<std::pair<DocumentEntry, std::size_t>> longest_key(const DocumentNode& map,
                                                                   std::string_view path) const;

  friend class DocumentNode;
  friend class DocumentBuilder;

  enum class Kind : std::uint8_t { Null, Scalar, Sequence, Map };
  struct Item {
    std::int32_t line = 0;
    std::int32_t column = 0;
    std::uint32_t first = 0;  // scalar: offset in text_; list, map: index in children_
    std::uint32_t count = 0;  // scalar: bytes; list: items kept; map: entries
    Kind kind = Kind::Null;
  };

  BlockArray<Item> items_;
  BlockArray<std::uint32_t> children_;  // a list's items; a map's keys and values, alternating
  std::string text_;                    // every scalar's text, one after the other
  std::unordered_map<std::uint32_t, std::size_t> written_;  // lists with items not kept
  bool has_root_ = false;
  std::uint32_t root_ = 0;

  // Each key of a map of more than kIndexedEntries entries and its first entry, built the
  // first time a path is followed through the map: every located problem walks its path, and
  // a map of a million keys (duplicates, unknown keys) took a search of them all per problem
  // (16 MiB of duplicate keys: 19 s). The keys are views of text_, which no longer changes.
  static constexpr std::size_t kIndexedEntries = 32;
  using KeyIndex = std::unordered_map<std::string_view, std::uint32_t>;
  mutable std::mutex key_indices_mutex_;  // documents are shared; the index is built once
  mutable std::unordered_map<std::uint32_t, KeyIndex> key_indices_;
};

// A problem found while the document is built. `field` is the path of the value ("" for the
// text as a whole).
struct DocumentProblem {
  DocumentMark mark;
  std::string field;
  std::string message;
};

// Builds the document of `text` (valid UTF-8; the first YAML document of it), passing every
// problem to `report`. Returns no document after a problem that stops the parser (a syntax
// error, nesting too deep, an alias without its anchor, text after the first document that is
// not YAML, more than limits::kMaxProblems raw control characters, refused at the first
// before parsing); one with problems otherwise, which the reader must not read further.
std::shared_ptr<const CaseDocument> read_document(
    const std::string& text, const std::function<void(DocumentProblem)>& report);

}  // namespace smacfit
