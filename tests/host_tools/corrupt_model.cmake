# Writes a copy of the model file IN to OUT with its schema_version set to 99, for the test
# that a model file of an unknown schema is refused with the JSON path in the message.
#   IN    a model file written by `roam learn`
#   OUT   the corrupted copy
file(READ "${IN}" text)
string(REPLACE "\"schema_version\": 1," "\"schema_version\": 99," corrupted "${text}")
if(corrupted STREQUAL text)
  message(FATAL_ERROR "${IN}: no \"schema_version\": 1 to corrupt")
endif()
file(WRITE "${OUT}" "${corrupted}")
