# The hostile-input campaign (campaign.py): bad worlds, URDFs, flags, plugins, run
# folders, a full disk and signals against the real binary, each checked against the README's rule
# for what a run leaves behind. It prints the counts: cases, crashes, hangs, partial outputs.
add_test(NAME hostile.campaign
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign.py $<TARGET_FILE:tocsim>
                 ${PROJECT_SOURCE_DIR} $<TARGET_FILE_DIR:broken_plugin_crashes>)
set_tests_properties(hostile.campaign PROPERTIES LABELS hostile TIMEOUT 900)
