# cmake -DIN=file.idl -DOUT=header.hpp -P embed_idl.cmake
# Writes a header with the IDL text as a raw string walk::msg::kIdlText.
file(READ ${IN} text)
string(FIND "${text}" ")walk_idl\"" bad)
if(NOT bad EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw string delimiter )walk_idl\"")
endif()
file(WRITE ${OUT}.tmp "// Generated from walk_types.idl; do not edit.\n#pragma once\nnamespace walk::msg {\n/// The text of idl/walk_types.idl (self-contained OMG IDL for every topic type).\ninline constexpr const char* kIdlText = R\"walk_idl(${text})walk_idl\";\n}  // namespace walk::msg\n")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
