# One GoogleTest binary mirroring src/. Tests whose suite or name contains "Slow" get the
# CTest label "slow" (image comparisons, long convergence runs); the rest are "fast".
find_package(GTest REQUIRED)

add_executable(viscache_tests
    support/scenes.cpp
    support/scene_factories.cpp
    support/film_helpers.cpp
    support/bsdf_test_util.cpp
    support/temp_files.cpp
    support/process.cpp
    # util
    util/transform_test.cpp
    util/text_file_test.cpp
    util/distribution_test.cpp
    util/sampling_test.cpp
    util/sample_sequence_test.cpp
    util/threads_test.cpp
    # scene: parsing
    scene/tokenizer_test.cpp
    scene/parser_test.cpp
    scene/ply_test.cpp
    scene/scene_builder_test.cpp
    scene/pixel_filter_test.cpp
    scene/mip_map_test.cpp
    scene/subdivide_test.cpp
    scene/camera_test.cpp
    scene/camera_path_test.cpp
    # scene: appearance
    scene/image_test.cpp
    scene/texture_test.cpp
    scene/microfacet_test.cpp
    scene/mix_lanes_test.cpp
    scene/material_test.cpp
    scene/material_factory_test.cpp
    # scene: lights
    scene/light_test.cpp
    scene/infinite_light_test.cpp
    scene/light_sampler_test.cpp
    scene/light_emission_test.cpp
    # accel
    accel/embree_scene_test.cpp
    # cache
    cache/paraboloid_test.cpp
    cache/texel_test.cpp
    cache/neighbours_test.cpp
    cache/correlation_test.cpp
    cache/refinement_test.cpp
    cache/query_test.cpp
    cache/record_grid_test.cpp
    cache/persistence_test.cpp
    cache/path_extension_test.cpp
    # render
    render/path_tracer_test.cpp
    render/visibility_test.cpp
    render/progressive_test.cpp
    render/film_test.cpp
    render/uv_footprint_test.cpp
    render/texture_filtering_test.cpp
    render/cornell_box_test.cpp
    render/cache_path_test.cpp
    render/refinement_budget_test.cpp
    render/split_tuner_test.cpp
    render/instant_radiosity_test.cpp
    render/pixel_end_answers_test.cpp
    render/ir_lanes_test.cpp
    # analysis
    analysis/image_metrics_test.cpp
    analysis/cache_view_test.cpp
    # apps/viewer: what `view` does without a window
    viewer/fly_camera_test.cpp
    viewer/view_script_test.cpp
    # apps: the real program on bad input, compare's methods, render's stats and signals
    apps/bad_input_test.cpp
    apps/compare_test.cpp
    apps/render_stats_test.cpp
    apps/interrupt_test.cpp
)
target_link_libraries(viscache_tests PRIVATE viscache_lib viscache_viewer_core GTest::gtest_main GTest::gmock)
target_include_directories(viscache_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(viscache_tests PRIVATE
    VISCACHE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VISCACHE_BINARY="$<TARGET_FILE:viscache>")
# tests/apps run the program itself.
add_dependencies(viscache_tests viscache)

include(GoogleTest)
gtest_discover_tests(viscache_tests TEST_FILTER "-*Slow*"
    PROPERTIES LABELS fast ENVIRONMENT "VISCACHE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_TIMEOUT 60)
gtest_discover_tests(viscache_tests TEST_FILTER "*Slow*"
    PROPERTIES LABELS slow ENVIRONMENT "VISCACHE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_TIMEOUT 60)

# The CLI end to end: exit codes and messages of the real program.
add_test(NAME cli_renders_default_scene
    COMMAND $<TARGET_FILE:viscache> render --spp 4 --res 64x64 --quiet
            --out ${CMAKE_CURRENT_BINARY_DIR}/cli_default.exr)
set_tests_properties(cli_renders_default_scene PROPERTIES LABELS fast)

# --threads holds for the whole render, and --stats says how many threads rendered.
add_test(NAME cli_render_keeps_to_its_threads
    COMMAND sh -c "set -e; rm -f \"$1/cli_threads.json\"
        \"$0\" render --spp 2 --res 32x32 --threads 1 --quiet --out \"$1/cli_threads.exr\" --stats \"$1/cli_threads.json\"
        grep -q '\"threads\": 1,' \"$1/cli_threads.json\""
        $<TARGET_FILE:viscache> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_render_keeps_to_its_threads PROPERTIES LABELS fast)

# Cache files end to end: build the built-in Cornell box's cache, then inspect and draw it.
add_test(NAME cli_cache_build_inspect_visualize
    COMMAND sh -c "set -e
        \"$0\" cache build --records 100 --map-res 32 --steps 20 --quiet --out \"$1/cli_cache.vcache\"
        \"$0\" cache inspect --json \"$1/cli_cache.vcache\" > \"$1/cli_cache.json\"
        grep -q '\"capacity\": 100' \"$1/cli_cache.json\"
        grep -q '\"map_resolution\": 32' \"$1/cli_cache.json\"
        grep -q '\"records\": [1-9]' \"$1/cli_cache.json\"
        \"$0\" cache visualize --cache \"$1/cli_cache.vcache\" --res 64x48 --quiet --out \"$1/cli_cache.png\"
        test -s \"$1/cli_cache.png\""
        $<TARGET_FILE:viscache> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_cache_build_inspect_visualize PROPERTIES LABELS fast)
# A file that is not a cache: one clear line and exit status 1, not a crash.
add_test(NAME cli_cache_inspect_refuses_other_files
    COMMAND sh -c "out=$(\"$0\" cache inspect \"$1\" 2>&1); status=$?; echo \"$out\"
        test $status -eq 1 && echo \"$out\" | grep -q 'CMakeLists.txt: not a viscache cache file'"
        $<TARGET_FILE:viscache> ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
set_tests_properties(cli_cache_inspect_refuses_other_files PROPERTIES LABELS fast)
# Ctrl-C during a render: the image so far is written with its sample count, exit status 130.
# The signal waits for the render line: before its handler is installed the program inherits
# sh's SIG_IGN for SIGINT in background jobs, and a fixed sleep lost that race under load.
add_test(NAME cli_interrupted_render_saves_its_image
    COMMAND sh -c "rm -f \"$1/cli_interrupted.exr\" \"$1/cli_interrupted.log\"
        \"$0\" render --spp 1000000 --res 64x64 --out \"$1/cli_interrupted.exr\" 2> \"$1/cli_interrupted.log\" &
        pid=$!; i=0
        until grep -q ' triangles, ' \"$1/cli_interrupted.log\" || test $i -ge 600; do sleep 0.1; i=$((i+1)); done
        kill -INT $pid; wait $pid; status=$?
        test $status -eq 130 && test -s \"$1/cli_interrupted.exr\" && test -s \"$1/cli_interrupted.png\""
        $<TARGET_FILE:viscache> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_interrupted_render_saves_its_image PROPERTIES LABELS fast)
# compare: three methods at equal time, their images and a JSON report.
add_test(NAME cli_compare_writes_every_method
    COMMAND sh -c "set -e; rm -rf \"$1/cli_compare\"
        \"$0\" compare --time 0.5 --res 32x32 --records 100 --map-res 32 --quiet --out-dir \"$1/cli_compare\" --json \"$1/cli_compare.json\"
        for f in path cache-path-b1 cache-path-b2; do test -s \"$1/cli_compare/$f.exr\"; grep -q \"\\\"$f\\\"\" \"$1/cli_compare.json\"; done
        test -s \"$1/cli_compare/compare.png\""
        $<TARGET_FILE:viscache> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_compare_writes_every_method PROPERTIES LABELS fast)
# bench ir: every mode's image and the reference land in --out-dir, made if absent.
add_test(NAME cli_bench_ir_writes_its_images
    COMMAND sh -c "set -e; rm -rf \"$1/cli_bench_ir\"
        \"$0\" bench ir --res 24x24 --frames 1 --reference-frames 2 --vpls 20 --records 50 --map-res 16 --quiet --out-dir \"$1/cli_bench_ir/images\" --json \"$1/cli_bench_ir/report.json\"
        for m in reference exact shadowmap cache; do test -s \"$1/cli_bench_ir/images/ir-$m.exr\"; done
        grep -q '\"speedup_cache_vs_shadowmap\"' \"$1/cli_bench_ir/report.json\"
        grep -q '\"speedup_bound_vs_shadowmap\"' \"$1/cli_bench_ir/report.json\""
        $<TARGET_FILE:viscache> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_bench_ir_writes_its_images PROPERTIES LABELS fast)
# bench throughput: path extensions and light samples, Embree's and the cache's, in one report.
add_test(NAME cli_bench_throughput_reports_light_samples
    COMMAND sh -c "set -e; rm -f \"$1/cli_bench_throughput.json\"
        \"$0\" bench throughput --records 100 --map-res 16 --vertices 4000 --repetitions 1 --quiet --json \"$1/cli_bench_throughput.json\"
        for k in ratio_snap ratio_light_sample embree_shadow light_sample light_sample_agreement; do grep -q \"\\\"$k\\\"\" \"$1/cli_bench_throughput.json\"; done"
        $<TARGET_FILE:viscache> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_bench_throughput_reports_light_samples PROPERTIES LABELS fast)
# bench scaling: both benches at each --subdivide level, each level in processes of its own;
# the built-in Cornell box has 32 triangles, so level 1 has 4 x 32.
add_test(NAME cli_bench_scaling_reports_each_level
    COMMAND sh -c "set -e; rm -f \"$1/cli_bench_scaling.json\"
        \"$0\" bench scaling --subdivide 0,1 --records 50 --vpls 20 --vertices 4000 --res 16x16 --frames 1 --reference-frames 2 --quiet --json \"$1/cli_bench_scaling.json\"
        grep -Eq '\"triangles\": 32(,|$)' \"$1/cli_bench_scaling.json\"
        grep -Eq '\"triangles\": 128(,|$)' \"$1/cli_bench_scaling.json\"
        for k in bvh_bytes ratio_snap speedup_cache_vs_shadowmap cache_build_s peak_rss_bytes; do grep -q \"\\\"$k\\\"\" \"$1/cli_bench_scaling.json\"; done"
        $<TARGET_FILE:viscache> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_bench_scaling_reports_each_level PROPERTIES LABELS fast)
# bench parameters: one run per record count and map resolution; a combination that needs
# more memory than the machine has left is reported as skipped, not allocated.
add_test(NAME cli_bench_parameters_reports_each_combination
    COMMAND sh -c "set -e; rm -f \"$1/cli_bench_parameters.json\"
        \"$0\" bench parameters --records 50,100,10000000 --map-res 16,1024 --steps 10 --pairs 500 --vertices 2000 --repetitions 1 --quiet --json \"$1/cli_bench_parameters.json\"
        test \"$(grep -c '\"map_res\"' \"$1/cli_bench_parameters.json\")\" -eq 6
        test \"$(grep -c '\"skipped\"' \"$1/cli_bench_parameters.json\")\" -eq 2
        for k in bytes build_s step_ms_median agreement_both_ends agreement_one_end cache_snap_mrays_s snap_within_5_percent_of_exact; do test \"$(grep -c \"\\\"$k\\\":\" \"$1/cli_bench_parameters.json\")\" -eq 4; done"
        $<TARGET_FILE:viscache> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli_bench_parameters_reports_each_combination PROPERTIES LABELS fast)
# scripts/plot_bench.py draws both reports (Debian's python3-matplotlib) and refuses others.
add_test(NAME plot_bench_draws_scaling_and_parameters
    COMMAND sh -c "set -e; d=\"$1/plot_bench\"; rm -rf \"$d\"; mkdir -p \"$d\"
        \"$0\" bench parameters --records 50,100 --map-res 16,32 --steps 5 --pairs 500 --vertices 2000 --repetitions 1 --quiet --json \"$d/parameters.json\"
        \"$0\" bench scaling --subdivide 0,1 --records 50 --vpls 20 --vertices 2000 --res 16x16 --frames 1 --reference-frames 2 --quiet --json \"$d/scaling.json\"
        \"$0\" bench visibility --records 50 --pairs 500 --quiet --json \"$d/visibility.json\"
        for r in parameters scaling; do \"$2\" \"$d/$r.json\" \"$d/$r.png\"; od -An -c -N4 \"$d/$r.png\" | grep -q 'P   N   G'; done
        if \"$2\" \"$d/visibility.json\" \"$d/visibility.png\" 2>\"$d/err\"; then exit 1; fi
        grep -q 'draws parameters, scaling' \"$d/err\""
        $<TARGET_FILE:viscache> ${CMAKE_CURRENT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/scripts/plot_bench.py)
set_tests_properties(plot_bench_draws_scaling_and_parameters PROPERTIES LABELS fast)

# Every image the docs show is in the tree and committed (the script says how).
add_test(NAME docs_images_are_in_the_tree
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/docs_images_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_images_are_in_the_tree PROPERTIES LABELS fast)

# `viscache view --script` in a real window, on a virtual display (Xvfb and Mesa's llvmpipe,
# from scripts/install-deps.sh), its screenshots checked.
if(VISCACHE_BUILD_VIEWER)
    add_test(NAME viewer_script_runs_in_a_window
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/view_window_test.sh $<TARGET_FILE:viscache>
                ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/view_window)
    set_tests_properties(viewer_script_runs_in_a_window PROPERTIES LABELS fast TIMEOUT 300)
endif()
# Without a display, `view` says so in one line and exits with status 1.
add_test(NAME cli_view_without_a_display_says_so
    COMMAND sh -c "out=$(env -u DISPLAY -u WAYLAND_DISPLAY \"$0\" view 2>&1); status=$?; echo \"$out\"
        test $status -eq 1 && test $(echo \"$out\" | wc -l) -eq 1 && echo \"$out\" | grep -q 'no display'"
        $<TARGET_FILE:viscache>)
set_tests_properties(cli_view_without_a_display_says_so PROPERTIES LABELS fast)

# mpirun -np 2 and 3 on this machine: path bit for bit, cache-path within noise, failing ranks.
if(VISCACHE_WITH_MPI)
    add_test(NAME mpi_render_across_ranks
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_render_test.sh $<TARGET_FILE:viscache>
                ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/mpi_render)
    set_tests_properties(mpi_render_across_ranks PROPERTIES LABELS fast TIMEOUT 300)
endif()

# The installed package: examples/consumer built against it (find_package and pkg-config),
# leaving its figures for the Python tests. Not in instrumented builds: the example is
# built without the sanitizers that the installed library would then need.
set(VISCACHE_CONSUMER_DIR ${CMAKE_BINARY_DIR}/tests/consumer)
if(NOT VISCACHE_SANITIZE AND NOT VISCACHE_FUZZ)
    add_test(NAME install_consumer_builds_against_the_package
        COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.sh ${CMAKE_BINARY_DIR}
                ${PROJECT_SOURCE_DIR} ${VISCACHE_CONSUMER_DIR})
    set_tests_properties(install_consumer_builds_against_the_package PROPERTIES
        LABELS fast FIXTURES_SETUP consumer_figures)
endif()

# The Python module (python/), with Debian's interpreter, numpy and pytest.
if(TARGET viscache_python)
    add_test(NAME python_module_tests
        COMMAND ${VISCACHE_PYTHON} -m pytest -q -p no:cacheprovider
                ${PROJECT_SOURCE_DIR}/python/tests)
    set_tests_properties(python_module_tests PROPERTIES LABELS fast
        FIXTURES_REQUIRED consumer_figures
        ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;VISCACHE_CLI=$<TARGET_FILE:viscache>;VISCACHE_CPP_FIGURES=${VISCACHE_CONSUMER_DIR}")
endif()
