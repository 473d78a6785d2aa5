# Writes the large inputs of the CLI's input-bound tests into DIR (generated, never committed):
#   deep.json        100 000 nested '[' (the JSON nesting limit is 64)
#   oversize.bin     a sparse file of 300 MiB (the input size limit is 256 MiB): nothing big is
#                    written, `truncate` only sets the length
#   huge_points.csv  3 000 000 points, x,y (about 16 MB), for `roam field --points`
#   huge_points_bad.csv  the same and a bad last row
#   DIR   where to write them
string(REPEAT "[" 100000 deep)
file(WRITE "${DIR}/deep.json" "${deep}")

file(REMOVE "${DIR}/oversize.bin")
execute_process(COMMAND truncate -s 300M "${DIR}/oversize.bin" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "truncate -s 300M ${DIR}/oversize.bin failed (${rc})")
endif()

string(REPEAT "1,2\n-3,0.5\n" 1500000 rows)
file(WRITE "${DIR}/huge_points.csv" "x,y\n${rows}")
file(WRITE "${DIR}/huge_points_bad.csv" "x,y\n${rows}1,x\n")
