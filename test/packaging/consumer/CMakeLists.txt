cmake_minimum_required(VERSION 3.18)
project(proxima_consumer LANGUAGES CXX)
find_package(proxima 0.1 REQUIRED)
add_executable(proxima_consumer main.cc)
target_link_libraries(proxima_consumer PRIVATE proxima::control proxima::offline
                      proxima::calibration proxima::closed_loop)
# A real PX4 log for the consumer to estimate on (passed by the test).
set(PROXIMA_ULOG "" CACHE FILEPATH "A .ulg file")
target_compile_definitions(proxima_consumer PRIVATE PROXIMA_ULOG="${PROXIMA_ULOG}")
