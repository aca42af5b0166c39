// XML namespace URIs of SOAP, WS-Security and the ONVIF services the drivers speak.
#pragma once

#include <string_view>

namespace ptzcov::soap::ns {

inline constexpr std::string_view kSoap12 = "http://www.w3.org/2003/05/soap-envelope";
inline constexpr std::string_view kSoap11 = "http://schemas.xmlsoap.org/soap/envelope/";
inline constexpr std::string_view kWsse =
    "http://docs.oasis-open.org/wss/2004/01/oasis-200401-wss-wssecurity-secext-1.0.xsd";
inline constexpr std::string_view kWsu =
    "http://docs.oasis-open.org/wss/2004/01/oasis-200401-wss-wssecurity-utility-1.0.xsd";
inline constexpr std::string_view kPasswordDigest =
    "http://docs.oasis-open.org/wss/2004/01/"
    "oasis-200401-wss-username-token-profile-1.0#PasswordDigest";
inline constexpr std::string_view kPasswordText =
    "http://docs.oasis-open.org/wss/2004/01/"
    "oasis-200401-wss-username-token-profile-1.0#PasswordText";
inline constexpr std::string_view kBase64Binary =
    "http://docs.oasis-open.org/wss/2004/01/"
    "oasis-200401-wss-soap-message-security-1.0#Base64Binary";
inline constexpr std::string_view kSchema = "http://www.onvif.org/ver10/schema";       // tt
inline constexpr std::string_view kDevice = "http://www.onvif.org/ver10/device/wsdl";  // tds
inline constexpr std::string_view kMedia = "http://www.onvif.org/ver10/media/wsdl";    // trt
inline constexpr std::string_view kPtz = "http://www.onvif.org/ver20/ptz/wsdl";        // tptz
inline constexpr std::string_view kError = "http://www.onvif.org/ver10/error";         // ter

}  // namespace ptzcov::soap::ns
