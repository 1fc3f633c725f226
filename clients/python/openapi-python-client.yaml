# openapi-python-client settings (scripts/clients.sh regenerates hplsv_client/ from openapi/openapi.json)
package_name_override: hplsv_client
project_name_override: hplsv-client
# /metrics and the training event stream are text: read them as text (the SSE follower in
# hplsv_extras streams the events)
# a map's thumbnail is bytes: a File
content_type_overrides:
  image/png: application/octet-stream
  application/openmetrics-text: text/plain
  text/event-stream: text/plain
