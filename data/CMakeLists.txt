# Generators of the bundled data (run by hand; tests check they reproduce the committed files).
add_executable(apsis_make_default_event generate/make_default_event.cpp)
target_link_libraries(apsis_make_default_event PRIVATE apsis_compute)
add_executable(apsis_make_models generate/make_models.cpp)
target_link_libraries(apsis_make_models PRIVATE apsis_render)
