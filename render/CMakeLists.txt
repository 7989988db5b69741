# Deterministic software rasteriser for previews, head renders and FID renders, and the head exports (glTF through
# Debian's tinygltf, OBJ + MTL) (render/). Built on framework/ only.
file(GLOB_RECURSE HF_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
find_package(TinyGLTF REQUIRED)
add_library(hf_render STATIC ${HF_RENDER_SOURCES})
target_link_libraries(hf_render PUBLIC hf_framework PRIVATE TinyGLTF::TinyGLTF)
