# cmake -DINPUT=file -DOUTPUT=header.h -DSYMBOL=name -P embed_text.cmake
# Writes `inline constexpr char name[] = ...;` holding the file's bytes as a raw string literal
# split into chunks (compilers limit the length of one literal).
file(READ ${INPUT} text)
string(LENGTH "${text}" length)
set(body "")
set(offset 0)
while(offset LESS length)
  string(SUBSTRING "${text}" ${offset} 8000 chunk)
  string(APPEND body "R\"pbgi(${chunk})pbgi\"\n")
  math(EXPR offset "${offset} + 8000")
endwhile()
file(WRITE ${OUTPUT} "// Generated from ${INPUT}; do not edit.\n#pragma once\ninline constexpr char ${SYMBOL}[] =\n${body};\n")
