# Deterministic software rasteriser for previews and FID renders (render/). Built on framework/ only.
file(GLOB_RECURSE HF_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(HF_RENDER_SOURCES)
  add_library(hf_render STATIC ${HF_RENDER_SOURCES})
  target_link_libraries(hf_render PUBLIC hf_framework)
else()  # no sources yet: a header-only target, so dependants link the same way
  add_library(hf_render INTERFACE)
  target_link_libraries(hf_render INTERFACE hf_framework)
endif()
