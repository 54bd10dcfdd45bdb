# The thin CLI: one file per subcommand.
add_executable(viscache
    main.cpp
    common_options.cpp
    interrupt.cpp
    scene_options.cpp
    render_command.cpp
    diff_command.cpp
    bench_command.cpp
    bench_cache_command.cpp
    cache_measurements.cpp
    compare_command.cpp
    cache_command.cpp
    cache_options.cpp
    ir_options.cpp
    bench_ir_command.cpp
    bench_scaling_command.cpp
    bench_parameters_command.cpp
    json_report.cpp
    view_command.cpp
    mpi_job.cpp
    frame_files.cpp
)
target_link_libraries(viscache PRIVATE viscache_lib CLI11::CLI11)
if(VISCACHE_WITH_MPI)
    target_link_libraries(viscache PRIVATE MPI::MPI_CXX)
    target_compile_definitions(viscache PRIVATE VISCACHE_HAVE_MPI=1)
endif()
if(VISCACHE_BUILD_VIEWER)
    target_link_libraries(viscache PRIVATE viscache_viewer)
    target_compile_definitions(viscache PRIVATE VISCACHE_HAVE_VIEWER=1)
else()
    target_link_libraries(viscache PRIVATE viscache_viewer_core)
endif()
target_compile_definitions(viscache PRIVATE VISCACHE_VERSION="${PROJECT_VERSION}")
