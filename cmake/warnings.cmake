# Warnings are set on each target of this project (target_compile_options, PRIVATE), not on the
# directory, so nothing of them reaches a project that uses tocsim, and third-party code compiled
# by an imported target keeps its own flags.
set(TOCSIM_WARNING_FLAGS -Wall -Wextra -Wpedantic)
if(TOCSIM_WARNINGS_AS_ERRORS)
  list(APPEND TOCSIM_WARNING_FLAGS -Werror)
endif()

# Adds the warning flags to every compiled target defined in `dir` and the folders below it.
function(tocsim_target_warnings_below dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY)$")
      target_compile_options(${target} PRIVATE ${TOCSIM_WARNING_FLAGS})
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(subdir IN LISTS subdirs)
    tocsim_target_warnings_below(${subdir})
  endforeach()
endfunction()
