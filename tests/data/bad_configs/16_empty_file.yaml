# expect: 16_empty_file.yaml:1: a config file holds exactly one top-level key
