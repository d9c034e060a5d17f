# The `design` command-line program and the study files that reproduce the thesis results.
add_executable(design_cli src/design_main.cc src/terminal_progress.cc)
set_target_properties(design_cli PROPERTIES OUTPUT_NAME design)
target_link_libraries(design_cli PRIVATE design::design CLI11::CLI11)
design_warnings(design_cli)
# The plot renderer sits beside the program in the build tree and after installation.
configure_file(plot/render_plots.py ${CMAKE_CURRENT_BINARY_DIR}/render_plots.py COPYONLY)
install(TARGETS design_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot/render_plots.py DESTINATION ${CMAKE_INSTALL_DATADIR}/design)
