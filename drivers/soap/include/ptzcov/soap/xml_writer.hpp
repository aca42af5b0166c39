// A minimal streaming XML writer and escapers for building SOAP requests and responses.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ptzcov::soap {

std::string escape_text(std::string_view s);
std::string escape_attr(std::string_view s);

// Writes elements by qualified name; the caller declares namespaces with attr("xmlns:p", uri).
class XmlWriter {
 public:
  XmlWriter& open(std::string_view qname);
  XmlWriter& attr(std::string_view name, std::string_view value);  // only right after open()
  XmlWriter& text(std::string_view s);
  XmlWriter& raw(std::string_view xml);  // a trusted fragment built by another writer
  XmlWriter& close();
  XmlWriter& leaf(std::string_view qname, std::string_view text_value);
  const std::string& str() const { return out_; }
  std::string take() { return std::move(out_); }

 private:
  void finish_start_tag();
  std::string out_;
  std::vector<std::string> open_;
  bool in_start_tag_ = false;
};

}  // namespace ptzcov::soap
