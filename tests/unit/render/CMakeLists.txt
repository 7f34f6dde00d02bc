# Unit tests of vdt::render: math and meshes without GL, then the GL pipeline on EGL (llvmpipe without a GPU).
vdt_add_test(test_render_math SOURCES test_render_math.cpp DEPS vdt::render)
vdt_add_test(test_render_gl SOURCES test_render_gl.cpp DEPS vdt::render TIMEOUT 180)
