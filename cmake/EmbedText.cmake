# Writes OUT_FILE, a C++ source defining `std::string_view NAME()` in
# namespace NAMESPACE that returns IN_FILE's text (a data file compiled in, so
# the binary finds it wherever it runs).
file(READ ${IN_FILE} text)
string(FIND "${text}" ")EMBED\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN_FILE} holds the raw string's delimiter )EMBED\"")
endif()
file(WRITE ${OUT_FILE}.tmp "// Generated from ${IN_FILE} by cmake/EmbedText.cmake: do not edit.\n#include <string_view>\nnamespace ${NAMESPACE} {\nstd::string_view ${NAME}() {\n  static constexpr char text[] = R\"EMBED(${text})EMBED\";\n  return {text, sizeof text - 1};\n}\n} // namespace ${NAMESPACE}\n")
file(COPY_FILE ${OUT_FILE}.tmp ${OUT_FILE} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT_FILE}.tmp)
