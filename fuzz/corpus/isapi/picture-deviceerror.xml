<?xml version="1.0" encoding="UTF-8" ?>
<ResponseStatus version="2.0"
  xmlns="http://www.isapi.org/ver20/XMLSchema">
  <statusCode>3</statusCode>
  <statusString>Device Error</statusString>
  <subStatusCode>deviceError</subStatusCode>
</ResponseStatus>
