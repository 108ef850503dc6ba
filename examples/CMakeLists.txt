include(smfPrograms)
smf_add_programs()
