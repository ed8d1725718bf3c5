# write_if_changed(FILE TEXT): writes TEXT to FILE unless FILE holds it already, so that a generated
# header keeps its time stamp, and the files that include it stay compiled, when nothing changed.
function(write_if_changed file text)
  set(_old "")
  if(EXISTS "${file}")
    file(READ "${file}" _old)
  endif()
  if(NOT _old STREQUAL text)
    file(WRITE "${file}" "${text}")
  endif()
endfunction()
