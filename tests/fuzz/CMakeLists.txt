# libFuzzer harnesses, one per request decoder and file loader. With VANTAGE_FUZZ (clang,
# scripts/fuzz) each links libFuzzer; otherwise each links replay_main.cc and ctest replays its
# seed corpus (corpus/NAME) and every input that once crashed it (regressions/NAME).
set(fuzz_harnesses rpc_requests model_import strategy_params server_config auth_file journal)
set(fuzz_needs_rpc_requests vantage::server)
set(fuzz_needs_model_import vantage::core)
set(fuzz_needs_strategy_params vantage::core)
set(fuzz_needs_server_config vantage::server)
set(fuzz_needs_auth_file vantage::server)
set(fuzz_needs_journal vantage::server)

foreach(name IN LISTS fuzz_harnesses)
  if(VANTAGE_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cc)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} fuzz_${name}.cc replay_main.cc)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_${name} ${inputs})
  endif()
  target_link_libraries(fuzz_${name} PRIVATE ${fuzz_needs_${name}})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
  vantage_target_options(fuzz_${name})
endforeach()

# The seed corpora's generator (run by hand after a proto change; see make_seeds.cc).
if(NOT VANTAGE_FUZZ)
  add_executable(fuzz_make_seeds make_seeds.cc)
  target_link_libraries(fuzz_make_seeds PRIVATE vantage::server)
  vantage_target_options(fuzz_make_seeds)
endif()
