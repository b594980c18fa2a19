# artisan_warnings(target): the project's warning set; -Werror with ARTISAN_WERROR.
function(artisan_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-deprecated-copy -Wno-missing-field-initializers
    $<$<BOOL:${ARTISAN_WERROR}>:-Werror>)
endfunction()

# artisan_add_test(NAME src... LIBS libs... [LABELS l...] [ENV k=v...])
function(artisan_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS;ENV" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} artisan_test_fixtures GTest::gtest_main)
  artisan_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "ARTISAN_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data;ARTISAN_SOURCE_DIR=${PROJECT_SOURCE_DIR};${T_ENV}")
  if(T_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()
