// Namespace-aware, read-only XML DOM over libxml2, hardened for untrusted camera bytes.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

struct _xmlNode;
struct _xmlDoc;

namespace ptzcov::soap {

// Matches any namespace (cameras in the field sometimes put elements in the wrong one).
inline constexpr std::string_view kAnyNs = "*";

// A non-owning view of one element; valid while its Document lives. Default = "not found".
class Element {
 public:
  Element() = default;
  explicit Element(const _xmlNode* node) : node_(node) {}

  explicit operator bool() const noexcept { return node_ != nullptr; }
  std::string_view local_name() const;
  std::string_view ns() const;  // "" when the element has no namespace
  bool is(std::string_view ns_uri, std::string_view local) const;

  // Direct element children only, in document order.
  std::vector<Element> children() const;
  std::vector<Element> children(std::string_view ns_uri, std::string_view local) const;
  Element child(std::string_view ns_uri, std::string_view local) const;
  Element first_child() const;
  // Depth-first search below this element (not including it).
  Element descendant(std::string_view ns_uri, std::string_view local) const;
  Element parent() const;

  // Concatenated text of all descendants; trimmed_text() strips XML whitespace at both ends.
  std::string text() const;
  std::string trimmed_text() const;
  // Unqualified attribute (the usual case in ONVIF), or a namespaced one.
  std::optional<std::string> attr(std::string_view name) const;
  std::optional<std::string> attr(std::string_view ns_uri, std::string_view name) const;
  // Resolves a QName prefix in scope at this element ("ter:NotAuthorized" -> ter's URI).
  std::optional<std::string> lookup_namespace(std::string_view prefix) const;

 private:
  const _xmlNode* node_ = nullptr;
};

struct ParseLimits {
  std::size_t max_bytes = 4u << 20;  // responses are a few kB; 4 MiB is generous
};

// Owns a parsed document. Move-only; Elements taken from it stay valid across moves.
class Document {
 public:
  Document();
  ~Document();
  Document(Document&&) noexcept;
  Document& operator=(Document&&) noexcept;

  // Never throws, never touches the network, refuses DTDs (no entity expansion at all).
  // On failure returns an empty document and sets error to a one-line reason.
  static Document parse(std::string_view bytes, std::string& error, const ParseLimits& limits = {});

  explicit operator bool() const noexcept { return doc_ != nullptr; }
  Element root() const;

 private:
  struct Free {
    void operator()(_xmlDoc* doc) const noexcept;
  };
  std::unique_ptr<_xmlDoc, Free> doc_;
};

std::string_view trim(std::string_view s) noexcept;
bool iequals(std::string_view a, std::string_view b) noexcept;
// A finite decimal number as cameras write them ("182", "-50", "+18.2", " 10 "): whitespace
// around it and a leading '+' allowed, nothing else; nullopt for anything else, NaN and inf.
std::optional<double> finite_number(std::string_view text) noexcept;

}  // namespace ptzcov::soap
