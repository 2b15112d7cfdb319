# cmake -DCOMPILER=... -DINCLUDE_DIRS="a|b" -DHEADER=proxima/x.h -DFORBIDDEN=ceres
#       -DWORK_DIR=... -P check_header_dependencies.cmake
#
# Compiles a unit that includes only HEADER, with only INCLUDE_DIRS on its
# path besides the compiler's own, and fails if any header it pulls in has
# a path component named FORBIDDEN. On Debian, Ceres' headers sit in
# /usr/include, which every compiler searches, so leaving its directory off
# the path proves nothing there: the list of headers read does.
file(MAKE_DIRECTORY ${WORK_DIR})
set(unit ${WORK_DIR}/only_header.cc)
file(WRITE ${unit} "#include \"${HEADER}\"\nint main() { return 0; }\n")
set(flags -std=c++17 -fsyntax-only -H)
string(REPLACE "|" ";" include_dirs "${INCLUDE_DIRS}")
foreach(dir ${include_dirs})
  list(APPEND flags -I${dir})
endforeach()
execute_process(COMMAND ${COMPILER} ${flags} ${unit}
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE headers)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${HEADER} does not compile on its own:\n${headers}")
endif()
string(REGEX MATCHALL "[^\n]*/${FORBIDDEN}/[^\n]*" found "${headers}")
if(found)
  list(JOIN found "\n" found)
  message(FATAL_ERROR "${HEADER} pulls in ${FORBIDDEN}:\n${found}")
endif()
string(REGEX MATCHALL "\n\\.[^\n]*" all "\n${headers}")
list(LENGTH all count)
message(STATUS "${HEADER}: ${count} headers, none under ${FORBIDDEN}/")
