// libxml2-backed DOM: parsing with network, DTD and entity expansion all off.
#include "ptzcov/soap/xml.hpp"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <mutex>

#include "ptzcov/soap/namespaces.hpp"

namespace ptzcov::soap {
namespace {

std::string_view sv(const xmlChar* s) {
  return s ? std::string_view(reinterpret_cast<const char*>(s)) : std::string_view();
}

// Field firmware sometimes uses a prefix it never declares ("SOAP-ENV:Envelope" with no xmlns).
// libxml2 then keeps the whole QName as the name; we split it and map the conventional prefixes.
std::string_view conventional_ns(std::string_view prefix) {
  struct P {
    std::string_view prefix, uri;
  };
  static constexpr P kKnown[] = {
      {"SOAP-ENV", ns::kSoap12}, {"soap", ns::kSoap12}, {"soapenv", ns::kSoap12},
      {"env", ns::kSoap12},      {"s", ns::kSoap12},    {"tt", ns::kSchema},
      {"tds", ns::kDevice},      {"trt", ns::kMedia},   {"tptz", ns::kPtz},
      {"ter", ns::kError},       {"wsse", ns::kWsse},   {"wsu", ns::kWsu}};
  for (const auto& k : kKnown) {
    if (k.prefix == prefix) return k.uri;
  }
  return {};
}

struct QName {
  std::string_view ns, local;
};

QName qname_of(const xmlNode* n) {
  const std::string_view name = sv(n->name);
  if (n->ns != nullptr) return {sv(n->ns->href), name};
  const auto colon = name.find(':');
  if (colon == std::string_view::npos) return {{}, name};
  return {conventional_ns(name.substr(0, colon)), name.substr(colon + 1)};
}

bool name_matches(const xmlNode* n, std::string_view ns_uri, std::string_view local) {
  if (n == nullptr || n->type != XML_ELEMENT_NODE) return false;
  const QName q = qname_of(n);
  if (q.local != local) return false;
  return ns_uri == kAnyNs || q.ns == ns_uri;
}

const xmlNode* find_below(const xmlNode* n, std::string_view ns_uri, std::string_view local,
                          int depth) {
  // libxml2 already caps nesting at 256 levels; the explicit bound keeps this obviously finite.
  if (depth > 512) return nullptr;
  for (const xmlNode* c = n->children; c != nullptr; c = c->next) {
    if (c->type != XML_ELEMENT_NODE) continue;
    if (name_matches(c, ns_uri, local)) return c;
    if (const xmlNode* d = find_below(c, ns_uri, local, depth + 1)) return d;
  }
  return nullptr;
}

void init_once() {
  static std::once_flag flag;
  std::call_once(flag, [] { xmlInitParser(); });
}

}  // namespace

std::string_view trim(std::string_view s) noexcept {
  constexpr std::string_view kWs = " \t\r\n";
  const auto b = s.find_first_not_of(kWs);
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(kWs);
  return s.substr(b, e - b + 1);
}

std::optional<double> finite_number(std::string_view text) noexcept {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

bool iequals(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto lower = [](char c) {
      return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
    };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

std::string_view Element::local_name() const {
  return node_ ? qname_of(node_).local : std::string_view();
}

std::string_view Element::ns() const {
  return node_ ? qname_of(node_).ns : std::string_view();
}

bool Element::is(std::string_view ns_uri, std::string_view local) const {
  return name_matches(node_, ns_uri, local);
}

std::vector<Element> Element::children() const {
  std::vector<Element> out;
  if (!node_) return out;
  for (const xmlNode* c = node_->children; c != nullptr; c = c->next) {
    if (c->type == XML_ELEMENT_NODE) out.emplace_back(c);
  }
  return out;
}

std::vector<Element> Element::children(std::string_view ns_uri, std::string_view local) const {
  std::vector<Element> out;
  if (!node_) return out;
  for (const xmlNode* c = node_->children; c != nullptr; c = c->next) {
    if (name_matches(c, ns_uri, local)) out.emplace_back(c);
  }
  return out;
}

Element Element::child(std::string_view ns_uri, std::string_view local) const {
  if (!node_) return {};
  for (const xmlNode* c = node_->children; c != nullptr; c = c->next) {
    if (name_matches(c, ns_uri, local)) return Element(c);
  }
  return {};
}

Element Element::first_child() const {
  if (!node_) return {};
  for (const xmlNode* c = node_->children; c != nullptr; c = c->next) {
    if (c->type == XML_ELEMENT_NODE) return Element(c);
  }
  return {};
}

Element Element::descendant(std::string_view ns_uri, std::string_view local) const {
  return node_ ? Element(find_below(node_, ns_uri, local, 0)) : Element();
}

Element Element::parent() const {
  if (!node_ || !node_->parent || node_->parent->type != XML_ELEMENT_NODE) return {};
  return Element(node_->parent);
}

std::string Element::text() const {
  if (!node_) return {};
  xmlChar* content = xmlNodeGetContent(node_);
  std::string out(sv(content));
  xmlFree(content);
  return out;
}

std::string Element::trimmed_text() const {
  return std::string(trim(text()));
}

std::optional<std::string> Element::attr(std::string_view name) const {
  if (!node_) return std::nullopt;
  for (const xmlAttr* a = node_->properties; a != nullptr; a = a->next) {
    if (a->ns == nullptr && sv(a->name) == name) {
      xmlChar* v = xmlNodeListGetString(node_->doc, a->children, 1);
      std::string out(sv(v));
      xmlFree(v);
      return out;
    }
  }
  return std::nullopt;
}

std::optional<std::string> Element::attr(std::string_view ns_uri, std::string_view name) const {
  if (!node_) return std::nullopt;
  for (const xmlAttr* a = node_->properties; a != nullptr; a = a->next) {
    if (sv(a->name) != name) continue;
    if (ns_uri != kAnyNs && sv(a->ns ? a->ns->href : nullptr) != ns_uri) continue;
    xmlChar* v = xmlNodeListGetString(node_->doc, a->children, 1);
    std::string out(sv(v));
    xmlFree(v);
    return out;
  }
  return std::nullopt;
}

std::optional<std::string> Element::lookup_namespace(std::string_view prefix) const {
  if (!node_) return std::nullopt;
  // Walk the in-scope declarations ourselves: xmlSearchNs wants a mutable node.
  for (const xmlNode* n = node_; n != nullptr && n->type == XML_ELEMENT_NODE; n = n->parent) {
    for (const xmlNs* d = n->nsDef; d != nullptr; d = d->next) {
      if (sv(d->prefix) == prefix) return std::string(sv(d->href));
    }
  }
  return std::nullopt;
}

Document::Document() = default;
Document::~Document() = default;
Document::Document(Document&&) noexcept = default;
Document& Document::operator=(Document&&) noexcept = default;

void Document::Free::operator()(_xmlDoc* doc) const noexcept {
  xmlFreeDoc(doc);
}

Element Document::root() const {
  return doc_ ? Element(xmlDocGetRootElement(doc_.get())) : Element();
}

Document Document::parse(std::string_view bytes, std::string& error, const ParseLimits& limits) {
  Document out;
  error.clear();
  if (bytes.empty()) {
    error = "empty document";
    return out;
  }
  if (bytes.size() > limits.max_bytes || bytes.size() > static_cast<std::size_t>(INT32_MAX)) {
    error = "document of " + std::to_string(bytes.size()) + " bytes exceeds the limit of " +
            std::to_string(limits.max_bytes);
    return out;
  }
  // SOAP forbids DTDs; refusing them up front rules out entity expansion attacks entirely.
  if (bytes.find("<!DOCTYPE") != std::string_view::npos) {
    error = "document type declarations are not allowed";
    return out;
  }
  // Cameras mislabel encodings (UTF-16 declared, UTF-8 sent) and mangle the declaration
  // (typographic quotes). Unless the bytes really are UTF-16, drop the declaration and read
  // UTF-8, which is what every ONVIF device actually sends.
  const char* encoding = nullptr;
  const bool utf16 = bytes.size() >= 2 && (bytes[0] == '\0' || bytes[1] == '\0' ||
                                           (bytes[0] == '\xFE' && bytes[1] == '\xFF') ||
                                           (bytes[0] == '\xFF' && bytes[1] == '\xFE'));
  if (!utf16) {
    encoding = "UTF-8";
    if (bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);
    const std::string_view lead = trim(bytes.substr(0, 6));
    if (lead.substr(0, 5) == "<?xml") {
      const auto end = bytes.find("?>");
      if (end == std::string_view::npos) {
        error = "XML declaration is not terminated";
        return out;
      }
      bytes.remove_prefix(end + 2);
    }
  }
  init_once();
  xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
  if (ctxt == nullptr) {
    error = "out of memory creating the XML parser";
    return out;
  }
  constexpr int kOptions = XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING |
                           XML_PARSE_NOCDATA;  // no NOENT, no DTDLOAD, no HUGE: on purpose
  xmlDocPtr doc = xmlCtxtReadMemory(ctxt, bytes.data(), static_cast<int>(bytes.size()), nullptr,
                                    encoding, kOptions);
  if (doc == nullptr || !ctxt->wellFormed) {
    const xmlError* e = xmlCtxtGetLastError(ctxt);
    std::string msg = (e && e->message) ? std::string(trim(e->message)) : "not well-formed";
    error = "XML parse error" + (e ? " at line " + std::to_string(e->line) : std::string()) + ": " +
            msg;
    if (doc) xmlFreeDoc(doc);
    xmlFreeParserCtxt(ctxt);
    return out;
  }
  xmlFreeParserCtxt(ctxt);
  out.doc_.reset(doc);
  if (doc->intSubset != nullptr || xmlDocGetRootElement(doc) == nullptr) {
    error = doc->intSubset ? "document type declarations are not allowed" : "no root element";
    out.doc_.reset();
  }
  return out;
}

}  // namespace ptzcov::soap
