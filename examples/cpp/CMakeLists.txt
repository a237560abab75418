# Two programs built against an installed eyesim, as a downstream project would:
#   cmake -S examples/cpp -B build/examples -Deyesim_DIR=$(python -c "import eyesim; print(eyesim.get_cmake_dir())")
cmake_minimum_required(VERSION 3.18)
project(eyesim_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(eyesim CONFIG REQUIRED)

add_executable(saccade saccade.cpp)
target_link_libraries(saccade PRIVATE eyesim::eyesim)

add_executable(head_vor head_vor.cpp)
target_link_libraries(head_vor PRIVATE eyesim::eyesim)
