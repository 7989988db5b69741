# Training losses (losses/): reconstruction, KL, GAN terms and their regularisers. Built on framework/ only.
file(GLOB_RECURSE HF_LOSSES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(HF_LOSSES_SOURCES)
  add_library(hf_losses STATIC ${HF_LOSSES_SOURCES})
  target_link_libraries(hf_losses PUBLIC hf_framework)
else()  # no sources yet: a header-only target, so dependants link the same way
  add_library(hf_losses INTERFACE)
  target_link_libraries(hf_losses INTERFACE hf_framework)
endif()
