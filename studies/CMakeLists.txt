# The `design` command-line program and the study files that reproduce the thesis results.
add_executable(design_cli src/design_main.cc src/terminal_progress.cc)
set_target_properties(design_cli PROPERTIES OUTPUT_NAME design)
target_link_libraries(design_cli PRIVATE design::design CLI11::CLI11)
# `design keys` reads the shipped studies: from the installed share/design/studies, else here.
target_compile_definitions(design_cli PRIVATE DESIGN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
design_warnings(design_cli)
# The plot renderer sits beside the program in the build tree and after installation.
configure_file(plot/render_plots.py ${CMAKE_CURRENT_BINARY_DIR}/render_plots.py COPYONLY)
install(TARGETS design_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot/render_plots.py DESTINATION ${CMAKE_INSTALL_DATADIR}/design)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/design/studies
        FILES_MATCHING PATTERN "*.toml" PATTERN "src" EXCLUDE PATTERN "plot" EXCLUDE)
