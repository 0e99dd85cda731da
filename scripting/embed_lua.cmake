# Wraps a Lua file in a C++ raw string literal, so the prelude stays a real .lua file that
# can be read and linted as Lua and still ships inside the binary.
#   cmake -DIN=prelude.lua -DOUT=prelude.lua.inc -P embed_lua.cmake
file(READ "${IN}" text)
string(FIND "${text}" ")adit_lua\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw string's end marker")
endif()
file(WRITE "${OUT}.tmp" "R\"adit_lua(\n${text})adit_lua\"\n")
file(RENAME "${OUT}.tmp" "${OUT}")
