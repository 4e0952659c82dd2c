# The store's suite, run against SQLite and PostgreSQL. One ctest test runs the whole executable
# (not one process per case, as gtest_discover_tests would), so the throwaway PostgreSQL
# cluster is started once.
find_package(SQLiteCpp REQUIRED)
add_executable(apsis_store_tests store_test.cpp)
target_link_libraries(apsis_store_tests PRIVATE apsis_store SQLiteCpp GTest::gtest_main)
target_include_directories(apsis_store_tests PRIVATE ${PROJECT_SOURCE_DIR})
if(APSIS_HAVE_PQXX)
  target_link_libraries(apsis_store_tests PRIVATE PkgConfig::PQXX)
else()
  target_compile_definitions(apsis_store_tests PRIVATE APSIS_NO_PQXX)
endif()
add_test(NAME StoreTests COMMAND apsis_store_tests)
set_tests_properties(StoreTests PROPERTIES LABELS store TIMEOUT 300)
