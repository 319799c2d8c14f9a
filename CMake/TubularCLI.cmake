# tubular_embed_cli_xml(<header> <xml-file> <variable>)
# Writes <header> defining `inline constexpr const char* <variable>` with the contents of the
# module's XML description, so the executable prints exactly the file Slicer reads.
function(tubular_embed_cli_xml header xml variable)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${xml})
  file(READ ${xml} content)
  file(WRITE ${header}.new "#pragma once\n// Generated from ${xml}; do not edit.\ninline constexpr const char* ${variable} = R\"CLIXML(${content})CLIXML\";\n")
  file(COPY_FILE ${header}.new ${header} ONLY_IF_DIFFERENT)
  file(REMOVE ${header}.new)
endfunction()

# tubular_add_cli_module(NAME <name> SOURCES <main.cxx> LIBRARIES <targets...>)
# Builds a Slicer CLI executable into the CLI modules folder, with its XML beside it.
function(tubular_add_cli_module)
  cmake_parse_arguments(ARG "" "NAME;XML" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBRARIES})
  set_target_properties(${ARG_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${TUBULAR_CLI_MODULES_DIR})
  configure_file(${ARG_XML} ${TUBULAR_CLI_MODULES_DIR}/${ARG_NAME}.xml COPYONLY)
endfunction()
