# Compiler options shared by every Vantage target.

# Sanitizers apply to the whole build so that every object and the link agree.
if(VANTAGE_SANITIZE)
  add_compile_options(-fsanitize=${VANTAGE_SANITIZE} -fno-omit-frame-pointer)
  # Undefined behaviour stops the program, so that tests and fuzzers see it.
  if(VANTAGE_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_link_options(-fsanitize=${VANTAGE_SANITIZE})
endif()

# The fuzz build instruments everything for libFuzzer's coverage; the harnesses link its main.
if(VANTAGE_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# vantage_target_options(<target>): the project's warnings, and -Werror when VANTAGE_WERROR.
function(vantage_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(VANTAGE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
