// SOAP envelope construction and response classification (body, fault, not SOAP at all).
#include "ptzcov/soap/envelope.hpp"

#include "ptzcov/soap/namespaces.hpp"
#include "ptzcov/soap/xml_writer.hpp"

namespace ptzcov::soap {

std::string build_envelope(std::string_view body_xml, std::string_view header_xml,
                           const std::vector<std::pair<std::string, std::string>>& extra_ns) {
  XmlWriter w;
  w.open("s:Envelope")
      .attr("xmlns:s", ns::kSoap12)
      .attr("xmlns:tt", ns::kSchema)
      .attr("xmlns:tds", ns::kDevice)
      .attr("xmlns:trt", ns::kMedia)
      .attr("xmlns:tptz", ns::kPtz)
      .attr("xmlns:ter", ns::kError);
  for (const auto& [prefix, uri] : extra_ns) w.attr("xmlns:" + prefix, uri);
  if (!header_xml.empty()) w.open("s:Header").raw(header_xml).close();
  w.open("s:Body").raw(body_xml).close();
  w.close();
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + w.take();
}

std::string build_fault(std::string_view code, std::string_view subcode, std::string_view reason) {
  XmlWriter w;
  w.open("s:Fault").open("s:Code").leaf("s:Value", code);
  if (!subcode.empty()) w.open("s:Subcode").leaf("s:Value", subcode).close();
  w.close();
  w.open("s:Reason").open("s:Text").attr("xml:lang", "en").text(reason).close().close();
  w.close();
  return build_envelope(w.str());
}

std::string_view local_part(std::string_view qname) noexcept {
  const auto colon = qname.rfind(':');
  return colon == std::string_view::npos ? qname : qname.substr(colon + 1);
}

SoapMessage parse_envelope(std::string_view bytes, const ParseLimits& limits) {
  SoapMessage m;
  if (trim(bytes).empty()) {
    m.error = "empty body";
    return m;
  }
  m.doc = Document::parse(bytes, m.error, limits);
  if (!m.doc) return m;
  const Element root = m.doc.root();
  const bool v12 = root.is(ns::kSoap12, "Envelope");
  const bool v11 = root.is(ns::kSoap11, "Envelope");
  if (!v12 && !v11) {
    m.error = "root element is <" + std::string(root.local_name()) + ">, not a SOAP Envelope";
    m.doc = Document();
    return m;
  }
  const std::string_view env_ns = v12 ? ns::kSoap12 : ns::kSoap11;
  m.envelope = root;
  m.header = root.child(env_ns, "Header");
  const Element body = root.child(env_ns, "Body");
  if (!body) {
    m.error = "SOAP Envelope without a Body";
    m.doc = Document();
    m.envelope = m.header = Element();
    return m;
  }
  m.body_first = body.first_child();
  if (m.body_first.is(env_ns, "Fault")) {
    m.kind = SoapKind::kFault;
    const Element f = m.body_first;
    if (v12) {
      const Element code = f.child(env_ns, "Code");
      m.fault.code = code.child(env_ns, "Value").trimmed_text();
      m.fault.subcode = code.child(env_ns, "Subcode").child(env_ns, "Value").trimmed_text();
      m.fault.reason = f.child(env_ns, "Reason").child(env_ns, "Text").trimmed_text();
    } else {
      // SOAP 1.1 children are unqualified.
      m.fault.code = f.child(kAnyNs, "faultcode").trimmed_text();
      m.fault.reason = f.child(kAnyNs, "faultstring").trimmed_text();
    }
    return m;
  }
  m.kind = SoapKind::kBody;
  return m;
}

}  // namespace ptzcov::soap
