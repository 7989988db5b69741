# The paper's networks (models/), each file citing the section it implements. Built on framework/ and datasets/.
file(GLOB_RECURSE HF_MODELS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(HF_MODELS_SOURCES)
  add_library(hf_models STATIC ${HF_MODELS_SOURCES})
  # OpenMeshTools: the Decimater of the mesh hierarchy (models/mesh_vae); OpenMesh's config is found by hf_framework;
  # hf_losses: the L1 of the perceptual loss (models/vgg19)
  target_link_libraries(hf_models PUBLIC hf_datasets hf_losses hf_framework OpenMeshTools)
else()  # no sources yet: a header-only target, so dependants link the same way
  add_library(hf_models INTERFACE)
  target_link_libraries(hf_models INTERFACE hf_datasets hf_framework)
endif()
