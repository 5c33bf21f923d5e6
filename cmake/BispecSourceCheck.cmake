# Sources are listed by hand in each CMakeLists.txt (a glob silently builds stray files and misses
# nothing when a file is forgotten at review). This check makes a forgotten file loud instead:
#   bispec_check_listed(<list file> <folder> <glob> <listed files...>)
# fails the configuration, naming every file that matches <folder>/<glob> and is not among <listed
# files> (paths relative to <folder>). A <glob> starting with "**/" looks into subfolders too. The
# glob is CONFIGURE_DEPENDS, so a file added later re-runs the check at the next build.
function(bispec_check_listed list_file folder pattern)
  if(pattern MATCHES "^\\*\\*/(.*)")
    file(GLOB_RECURSE found CONFIGURE_DEPENDS RELATIVE ${folder} ${folder}/${CMAKE_MATCH_1})
  else()
    file(GLOB found CONFIGURE_DEPENDS RELATIVE ${folder} ${folder}/${pattern})
  endif()
  set(missing "")
  foreach(path IN LISTS found)
    if(NOT path IN_LIST ARGN)
      list(APPEND missing ${path})
    endif()
  endforeach()
  if(missing)
    list(JOIN missing "\n  " missing_text)
    message(FATAL_ERROR "these files under ${folder} are not listed in ${list_file}; add them there "
                        "(or delete them):\n  ${missing_text}")
  endif()
endfunction()
