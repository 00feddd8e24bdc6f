# stride_transcription: the multiple-shooting NLP over an OCP (ocp/) and an integrator
# (integrators/), the layer above both.
add_library(stride_transcription STATIC multiple_shooting.cpp)
target_include_directories(stride_transcription PUBLIC $<BUILD_INTERFACE:${STRIDE_INCLUDE_DIR}>)
target_link_libraries(stride_transcription PUBLIC stride_ocp stride_integrators)
