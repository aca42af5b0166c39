// SOAP envelopes: building, parsing bodies and faults from fixtures, and non-SOAP replies.
#include <gtest/gtest.h>

#include "fixtures.hpp"
#include "ptzcov/soap/envelope.hpp"
#include "ptzcov/soap/namespaces.hpp"

using namespace ptzcov::soap;

TEST(Envelope, BuildsAParseableSoap12Envelope) {
  const std::string env = build_envelope("<tds:GetSystemDateAndTime/>");
  SoapMessage m = parse_envelope(env);
  ASSERT_EQ(m.kind, SoapKind::kBody) << m.error;
  EXPECT_TRUE(m.body_first.is(ns::kDevice, "GetSystemDateAndTime"));
  EXPECT_FALSE(m.header);
}

TEST(Envelope, ParsesTheFaultFixture) {
  SoapMessage m = parse_envelope(ptzcov::test::agsh("Error.xml"));
  ASSERT_EQ(m.kind, SoapKind::kFault) << m.error;
  EXPECT_EQ(m.fault.code, "fault code");
  EXPECT_EQ(m.fault.subcode, "ter:fault subcode");
  EXPECT_EQ(m.fault.reason, "fault reason");
}

TEST(Envelope, BuiltFaultRoundTrips) {
  SoapMessage m =
      parse_envelope(build_fault("s:Sender", "ter:NotAuthorized", "Sender not authorized"));
  ASSERT_EQ(m.kind, SoapKind::kFault);
  EXPECT_EQ(m.fault.code, "s:Sender");
  EXPECT_EQ(m.fault.subcode, "ter:NotAuthorized");
  EXPECT_EQ(local_part(m.fault.subcode), "NotAuthorized");
  EXPECT_EQ(m.fault.reason, "Sender not authorized");
}

TEST(Envelope, Soap11FaultsAreUnderstood) {
  SoapMessage m = parse_envelope(
      R"(<e:Envelope xmlns:e="http://schemas.xmlsoap.org/soap/envelope/"><e:Body><e:Fault><faultcode>e:Client</faultcode><faultstring>bad</faultstring></e:Fault></e:Body></e:Envelope>)");
  ASSERT_EQ(m.kind, SoapKind::kFault);
  EXPECT_EQ(m.fault.code, "e:Client");
  EXPECT_EQ(m.fault.reason, "bad");
}

TEST(Envelope, BodiesOfTheOperationsTheDriverUses) {
  const std::pair<const char*, const char*> ops[] = {
      {"GetSystemDateAndTime.xml", "GetSystemDateAndTimeResponse"},
      {"GetCapabilities.xml", "GetCapabilitiesResponse"},
      {"GetServices.xml", "GetServicesResponse"},
      {"GetDeviceInformation.xml", "GetDeviceInformationResponse"},
      {"GetProfiles.xml", "GetProfilesResponse"},
      {"GetConfigurations.xml", "GetConfigurationsResponse"},
      {"GetConfigurationOptions.xml", "GetConfigurationOptionsResponse"},
      {"GetStatus.xml", "GetStatusResponse"},
      {"ptz.AbsoluteMove.xml", "AbsoluteMoveResponse"},
      {"ptz.Stop.xml", "StopResponse"},
      {"GetSnapshotUri.xml", "GetSnapshotUriResponse"},
      {"Unsubscribe.xml", "UnsubscribeResponse"},
      {"SetScopes.xml", "SetScopesResponse"},  // template-tagged
  };
  for (const auto& [file, element] : ops) {
    SoapMessage m = parse_envelope(ptzcov::test::agsh(file));
    ASSERT_EQ(m.kind, SoapKind::kBody) << file << ": " << m.error;
    EXPECT_EQ(m.body_first.local_name(), element) << file;
  }
  for (int n = 1; n <= 18; ++n) {
    SoapMessage m = parse_envelope(ptzcov::test::bosch_response(n));
    ASSERT_EQ(m.kind, SoapKind::kBody) << n << ": " << m.error;
    EXPECT_NE(m.body_first.local_name().find("Response"), std::string_view::npos) << n;
  }
}

TEST(Envelope, NonSoapBodiesAreClassified) {
  const char* html = "<html><head><title>401 Unauthorized</title></head><body>no</body></html>";
  SoapMessage m = parse_envelope(html);
  EXPECT_EQ(m.kind, SoapKind::kNotSoap);
  EXPECT_NE(m.error.find("<html>"), std::string::npos) << m.error;
  EXPECT_EQ(parse_envelope("").kind, SoapKind::kNotSoap);
  EXPECT_EQ(parse_envelope("  \r\n").error, "empty body");
  EXPECT_EQ(parse_envelope("\xff\xd8\xff\xe0garbage").kind, SoapKind::kNotSoap);
  EXPECT_EQ(parse_envelope(R"(<Envelope xmlns="http://www.w3.org/2003/05/soap-envelope"/>)").error,
            "SOAP Envelope without a Body");
}
