# `viscache view`. Its core (camera, settings, scripts, the render thread, tone mapping) needs
# no window, so the tests link it in every build; the window itself (GLFW, OpenGL through
# libepoxy, Dear ImGui) is built only with VISCACHE_BUILD_VIEWER.
add_library(viscache_viewer_core STATIC
    fly_camera.cpp
    view_settings.cpp
    view_script.cpp
    script_runner.cpp
    render_worker.cpp
    tone_map.cpp
)
target_include_directories(viscache_viewer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(viscache_viewer_core PUBLIC viscache_lib PRIVATE nlohmann_json::nlohmann_json fmt::fmt)

if(VISCACHE_BUILD_VIEWER)
    add_library(viscache_viewer STATIC
        viewer.cpp
        viewer_panel.cpp
    )
    target_link_libraries(viscache_viewer PUBLIC viscache_viewer_core
        PRIVATE PkgConfig::VIEWER_GUI fmt::fmt)
endif()
