# openapi-python-client's settings for the smoke test (tests/tests/generated_clients.rs).
project_name_override: gaitlab-client
package_name_override: gaitlab_client
# The generated code is used as generated: no formatter runs over it.
post_hooks: []
# The F/T ZMP endpoint's CSV upload is a plain text body: sent as bytes.
content_type_overrides:
  text/csv: application/octet-stream
