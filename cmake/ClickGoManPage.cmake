# cmake -P: a man page from a program's --help (what help2man does, without the dependency).
# -DPROGRAM=path -DNAME=name -DSUMMARY="one line" -DVERSION=x.y.z -DOUT=dir/name.1
# Writes OUT.gz (gzip -9n: no name, no time stamp).
set(ENV{QT_QPA_PLATFORM} offscreen)  # the console parses --help after creating its QApplication
execute_process(COMMAND ${PROGRAM} --help OUTPUT_VARIABLE help ERROR_VARIABLE err
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR help STREQUAL "")
  message(FATAL_ERROR "${PROGRAM} --help failed (${rc}): ${err}")
endif()
string(REPLACE "\\" "\\e" help "${help}")
string(REPLACE "-" "\\-" help "${help}")
string(REGEX REPLACE "(^|\n)([.'])" "\\1\\\\&\\2" help "${help}")
string(REPLACE "-" "\\-" name_escaped "${NAME}")
set(page ".TH ${NAME_UPPER} 1 \"\" \"ClickGo ${VERSION}\" \"User Commands\"
.SH NAME
${name_escaped} \\- ${SUMMARY}
.SH SYNOPSIS
.B ${name_escaped}
[\\fIOPTIONS\\fR]
.SH DESCRIPTION
The options, as \\fB${name_escaped} \\-\\-help\\fR prints them:
.PP
.nf
${help}.fi
.SH SEE ALSO
The documentation in /usr/share/doc/clickgo\\-agent, /usr/share/doc/clickgo\\-console and
/usr/share/doc/clickgo\\-tools.
")
get_filename_component(dir ${OUT} DIRECTORY)
file(MAKE_DIRECTORY ${dir})
file(WRITE ${OUT} "${page}")
execute_process(COMMAND gzip -9nf ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip ${OUT} failed")
endif()
