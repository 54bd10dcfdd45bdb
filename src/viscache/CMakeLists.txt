# The library: all logic lives here; apps/ and tests/ link it.
add_library(viscache_lib
    # util
    util/log.cpp
    util/memory.cpp
    util/transform.cpp
    util/progress.cpp
    util/distribution.cpp
    util/simd.cpp
    util/text_file.cpp
    util/sample_sequence.cpp
    # scene: parsing (tokenizer -> parser -> builder)
    scene/tokenizer.cpp
    scene/params.cpp
    scene/parser.cpp
    scene/scene_builder.cpp
    scene/pixel_filter.cpp
    scene/sampler.cpp
    scene/subdivide.cpp
    scene/scene_loader.cpp
    scene/load_context.cpp
    scene/ply.cpp
    scene/shapes.cpp
    scene/mesh_import.cpp
    scene/default_scenes.cpp
    scene/scene.cpp
    scene/camera.cpp
    scene/camera_path.cpp
    # scene: appearance
    scene/image.cpp
    scene/image_cache.cpp
    scene/mip_map.cpp
    scene/texture_factory.cpp
    scene/microfacet.cpp
    scene/lobe_mix.cpp
    scene/bxdf.cpp
    scene/bxdf_lanes.cpp
    scene/mix_lanes.cpp
    scene/diffuse_bxdf.cpp
    scene/microfacet_bxdf.cpp
    scene/specular_bxdf.cpp
    scene/dielectric_bxdf.cpp
    scene/fresnel_blend_bxdf.cpp
    scene/lobe_material.cpp
    scene/materials.cpp
    scene/mix_material.cpp
    scene/material_factory.cpp
    # scene: lights
    scene/light_factory.cpp
    scene/light_sampler.cpp
    scene/lights/point_light.cpp
    scene/lights/spot_light.cpp
    scene/lights/distant_light.cpp
    scene/lights/infinite_light.cpp
    scene/lights/area_light.cpp
    # accel
    accel/embree_scene.cpp
    # cache: the visibility cache (SPEC 2-6)
    cache/map_layout.cpp
    cache/visibility_cache.cpp
    cache/record_index.cpp
    cache/map_renderer.cpp
    cache/texel_encoding_lanes.cpp
    cache/neighbours.cpp
    cache/correlation.cpp
    cache/correlation_lanes.cpp
    cache/importance.cpp
    cache/placement.cpp
    cache/refinement.cpp
    cache/refinement_loop.cpp
    cache/query.cpp
    cache/query_lanes.cpp
    cache/point_check_lanes.cpp
    cache/record_grid.cpp
    cache/grid_pick_lanes.cpp
    cache/path_extension.cpp
    cache/scene_fingerprint.cpp
    cache/persistence.cpp
    # render
    render/film.cpp
    render/scene_setup.cpp
    render/progressive.cpp
    render/render_metadata.cpp
    render/path_tracer.cpp
    render/vertex_shading.cpp
    render/split_tuner.cpp
    render/uv_footprint.cpp
    render/visibility.cpp
    render/cache_backend.cpp
    render/cache_path_tracer.cpp
    render/integrator_factory.cpp
    render/frame_refinement.cpp
    render/refinement_budget.cpp
    render/vpl.cpp
    render/instant_radiosity.cpp
    render/ir_shading.cpp
    render/ir_primary.cpp
    render/ir_lanes.cpp
    render/record_answers.cpp
    render/pixel_end_answers.cpp
    # analysis
    analysis/cache_view.cpp
    analysis/image_metrics.cpp
    analysis/ray_workload.cpp
    # api: the installed, stable interface (api/viscache.h)
    api/scene_api.cpp
    api/cache_api.cpp
    api/render_api.cpp
)
target_include_directories(viscache_lib PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(viscache_lib
    PUBLIC fmt::fmt TBB::tbb nlohmann_json::nlohmann_json PkgConfig::IMATH
    PRIVATE embree PkgConfig::OIIO assimp::assimp nanoflann::nanoflann Threads::Threads hwy::hwy)
# Position-independent, so that the Python module (a shared object) can link it; semantic
# interposition off keeps the compiler inlining across the library's own functions as it
# does without -fPIC.
set_target_properties(viscache_lib PROPERTIES OUTPUT_NAME viscache POSITION_INDEPENDENT_CODE ON
    EXPORT_NAME viscache)
target_compile_options(viscache_lib PRIVATE -fno-semantic-interposition)
set_source_files_properties(api/scene_api.cpp PROPERTIES
    COMPILE_DEFINITIONS VISCACHE_VERSION="${PROJECT_VERSION}")

# Instant radiosity's per-pixel loops (geometry terms, map projections in cache/query.h's
# mapSeesBatch) vectorise only when floating-point comparisons and selects may not trap;
# nothing in viscache reads floating-point exception flags.
set_source_files_properties(render/instant_radiosity.cpp render/ir_shading.cpp
    render/record_answers.cpp
    PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
# The grid's pick: its candidate weights (RecordGrid::laneWeights) if-convert only without
# trapping math, as above; and one query at a time (pick) and in lanes (pickBatch) it must
# choose alike, so no fused multiply-adds in either. The lanes read a list's 16- and 8-bit
# copies as 32-bit words (gathers), which strict aliasing would not allow.
set_source_files_properties(cache/record_grid.cpp
    PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=off")
set_source_files_properties(cache/grid_pick_lanes.cpp
    PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-strict-aliasing")
# correlation() in lanes must count what the scalar CorrelationEstimator::agreement counts
# (a test holds it to that): no fused multiply-adds in either, whatever the target has.
set_source_files_properties(cache/correlation.cpp cache/correlation_lanes.cpp
    PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The same for the ray points' checks: snapBatch's lanes and extend's scalar pointChecks
# must pick the same texels.
set_source_files_properties(cache/path_extension.cpp cache/point_check_lanes.cpp
    PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# And for the texels' encodings: the map renderer's lanes must give encodeOctahedral's bits.
set_source_files_properties(cache/texel_encoding_lanes.cpp
    PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# A path tracer's round evaluates its shading points' BSDFs in lanes (mix_lanes.cpp) and must
# get the bits of the lobes' scalar eval and pdf: no fused multiply-adds in either. The
# files that also compile the lobes' inline math (fresnel.h, microfacet.h) are included,
# since the linker keeps any one of its copies.
set_source_files_properties(scene/mix_lanes.cpp scene/lobe_mix.cpp scene/diffuse_bxdf.cpp
    scene/fresnel_blend_bxdf.cpp scene/microfacet_bxdf.cpp scene/microfacet.cpp
    scene/specular_bxdf.cpp scene/dielectric_bxdf.cpp scene/materials.cpp
    scene/lobe_material.cpp scene/mix_material.cpp
    PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
