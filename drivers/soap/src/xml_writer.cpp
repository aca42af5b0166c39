// XmlWriter: escapes everything the caller passes as text or attribute value.
#include "ptzcov/soap/xml_writer.hpp"

namespace ptzcov::soap {
namespace {

void append_escaped(std::string& out, std::string_view s, bool attr) {
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        if (attr)
          out += "&quot;";
        else
          out += c;
        break;
      case '\'':
        if (attr)
          out += "&apos;";
        else
          out += c;
        break;
      case '\r':
        out += "&#13;";
        break;  // would otherwise be normalised away by the reader
      default:
        // Control characters are not representable in XML 1.0; drop rather than emit garbage.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') break;
        if (attr && (c == '\n' || c == '\t')) {
          out += (c == '\n') ? "&#10;" : "&#9;";
          break;
        }
        out += c;
    }
  }
}

}  // namespace

std::string escape_text(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  append_escaped(out, s, false);
  return out;
}

std::string escape_attr(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  append_escaped(out, s, true);
  return out;
}

void XmlWriter::finish_start_tag() {
  if (in_start_tag_) {
    out_ += '>';
    in_start_tag_ = false;
  }
}

XmlWriter& XmlWriter::open(std::string_view qname) {
  finish_start_tag();
  out_ += '<';
  out_ += qname;
  open_.emplace_back(qname);
  in_start_tag_ = true;
  return *this;
}

XmlWriter& XmlWriter::attr(std::string_view name, std::string_view value) {
  if (!in_start_tag_) return *this;  // misuse: ignore rather than produce broken XML
  out_ += ' ';
  out_ += name;
  out_ += "=\"";
  append_escaped(out_, value, true);
  out_ += '"';
  return *this;
}

XmlWriter& XmlWriter::text(std::string_view s) {
  finish_start_tag();
  append_escaped(out_, s, false);
  return *this;
}

XmlWriter& XmlWriter::raw(std::string_view xml) {
  finish_start_tag();
  out_ += xml;
  return *this;
}

XmlWriter& XmlWriter::close() {
  if (open_.empty()) return *this;
  if (in_start_tag_) {
    out_ += "/>";
    in_start_tag_ = false;
  } else {
    out_ += "</";
    out_ += open_.back();
    out_ += '>';
  }
  open_.pop_back();
  return *this;
}

XmlWriter& XmlWriter::leaf(std::string_view qname, std::string_view text_value) {
  return open(qname).text(text_value).close();
}

}  // namespace ptzcov::soap
