# Every subfolder with a CMakeLists.txt is one group (one layer or service). Project headers are
# included by their path from the repository root, as everywhere ("tests/integration/common/harness.hpp").
include_directories(${PROJECT_SOURCE_DIR})
file(GLOB _subdirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _subdirs)
foreach(_d ${_subdirs})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${_d} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()
