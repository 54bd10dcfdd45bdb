# Sourced by view_window_test.sh (bash).
#
# In a sanitizer build, LeakSanitizer (exit status 23) finds 112 bytes in 2 blocks that Mesa's
# driver allocated after Dear ImGui's OpenGL 3 backend compiled its shaders: GLFW closes the
# display at glfwTerminate, the driver (swrast_dri.so) is unloaded, and its blocks lose their
# roots. A dozen lines with GLFW, the ImGui backends and Mesa alone leak the same; viscache
# does not take part. Only such a report passes: each leaked block allocated from code no
# longer loaded ("<unknown module>" right above the allocator). Any other leak still fails.
leaks_only_from_unloaded_code() {
    grep -q "ERROR: LeakSanitizer" "$1" && ! grep -q "ERROR: AddressSanitizer\|runtime error" "$1" || return 1
    ! awk '/^(Direct|Indirect) leak of/ {block=1; next}
           block && /#1 / {if ($0 !~ /\(<unknown module>\)$/) bad=1; block=0}
           END {exit bad ? 0 : 1}' "$1"
}

# expect_status WANT LOG COMMAND...: runs COMMAND with stderr into LOG; fails unless it exits
# with WANT (or with 23 for a leak report that leaks_only_from_unloaded_code accepts).
expect_status() {
    local want=$1 log=$2 status=0
    shift 2
    "$@" 2> "$log" || status=$?
    if [ "$status" -eq 23 ] && leaks_only_from_unloaded_code "$log"; then status=$want; fi
    [ "$status" -eq "$want" ] || { cat "$log"; echo "status $status, expected $want"; return 1; }
}
