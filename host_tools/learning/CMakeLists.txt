# roam_learning: the motion learner (demonstrations → model, OpenCV core and libsvm) and the
# LASA-benchmark metrics (pure).
# Debian's libopencv-core-dev and libsvm-dev ship no CMake package files: find them directly.
find_path(OPENCV_CORE_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_CORE_LIBRARY opencv_core REQUIRED)
add_library(roam_opencv_core INTERFACE)
target_include_directories(roam_opencv_core SYSTEM INTERFACE ${OPENCV_CORE_INCLUDE_DIR})
target_link_libraries(roam_opencv_core INTERFACE ${OPENCV_CORE_LIBRARY})
find_path(LIBSVM_INCLUDE_DIR svm.h PATH_SUFFIXES libsvm REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
add_library(roam_libsvm INTERFACE)
target_include_directories(roam_libsvm SYSTEM INTERFACE ${LIBSVM_INCLUDE_DIR})
target_link_libraries(roam_libsvm INTERFACE ${LIBSVM_LIBRARY})

add_library(roam_learning STATIC src/learner.cpp src/metrics.cpp)
add_library(roam::learning ALIAS roam_learning)
target_include_directories(roam_learning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(roam_learning PUBLIC roam::schema roam::demonstrations
                                    PRIVATE roam_opencv_core roam_libsvm roam_warnings)
