# Compiler options shared by every Vantage target.

# Sanitizers apply to the whole build so that every object and the link agree.
if(VANTAGE_SANITIZE)
  add_compile_options(-fsanitize=${VANTAGE_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${VANTAGE_SANITIZE})
endif()

# vantage_target_options(<target>): the project's warnings, and -Werror when VANTAGE_WERROR.
function(vantage_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(VANTAGE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
