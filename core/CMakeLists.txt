find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)  # header-only: Math (TOMS 748, Brent)

add_library(whirlbench_core
  src/errors.cpp
  src/outcome.cpp
  src/scene.cpp
  src/impact_law.cpp
  src/flight_law.cpp
  src/impact_map.cpp
  src/precession.cpp
  src/free_flight.cpp
  src/full_model.cpp
  src/full_model/flight.cpp
  src/full_model/contact.cpp
  src/full_model/stick.cpp
  src/full_model/events.cpp
)
add_library(whirlbench::core ALIAS whirlbench_core)
target_include_directories(whirlbench_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(whirlbench_core PUBLIC Eigen3::Eigen PRIVATE Boost::headers)
target_compile_features(whirlbench_core PUBLIC cxx_std_20)
set_target_properties(whirlbench_core PROPERTIES EXPORT_NAME core OUTPUT_NAME whirlbench_core)
whirlbench_set_warnings(whirlbench_core)

install(TARGETS whirlbench_core EXPORT whirlbenchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT whirlbenchTargets NAMESPACE whirlbench:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/whirlbench)
