# Writes the build's provenance (cmake -P): the commit the sources are at, whether tracked files
# differed from it, the compiler and the flags, as "key: value" lines in OUT. The file is rewritten
# only when its text changes, so a build that changed nothing leaves it (and its time) alone.
# Inputs: REPO (the source folder), OUT, FLAGS, COMPILER, BUILD_TYPE.
set(commit "unknown")
set(dirty "unknown")
find_program(GIT git)
if(GIT)
  execute_process(COMMAND ${GIT} -C ${REPO} rev-parse HEAD OUTPUT_VARIABLE c RESULT_VARIABLE rc
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(rc EQUAL 0)
    set(commit ${c})
    execute_process(COMMAND ${GIT} -C ${REPO} status --porcelain --untracked-files=no
                    OUTPUT_VARIABLE s RESULT_VARIABLE rc2 ERROR_QUIET)
    if(rc2 EQUAL 0)
      if(s STREQUAL "")
        set(dirty "false")
      else()
        set(dirty "true")
      endif()
    endif()
  endif()
endif()
string(STRIP "${FLAGS}" FLAGS)
set(text "commit: ${commit}\ndirty: ${dirty}\nbuild_type: ${BUILD_TYPE}\ncompiler: ${COMPILER}\ncxx_flags: ${FLAGS}\n")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
