# docs/ and api/openapi.json held to the code: the OpenAPI document linted (redocly) and run
# through a validating proxy (prism) in front of ptzcovd; every example of docs/ executed against
# ptzcovd and camsim; the configuration reference and the API page checked against the parser
# and the document. npm tooling locked in tests/docs/package-lock.json (run.sh installs it).
find_program(PTZCOV_NODE node)
find_program(PTZCOV_NPM npm)
if(PTZCOV_NODE AND PTZCOV_NPM)
  ptzcov_node_tests(docs ENTRIES "openapi_lint:lint:60" "openapi_prism:prism.test.mjs:150"
                    "api_page:api_page.test.mjs:30" "configuration:configuration.test.mjs:60"
                    "examples:examples.test.mjs:150")
  # npm ci is not safe to run twice at once in one directory: the first test to need it installs.
  set_tests_properties(docs.openapi_lint docs.openapi_prism docs.api_page docs.configuration
                       docs.examples PROPERTIES RESOURCE_LOCK ptzcov_docs_npm)
else()
  message(STATUS "docs: node/npm missing, docs tests skipped")
endif()
