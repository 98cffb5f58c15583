# FDI_SANITIZE=ON instruments every target with ASan + UBSan and makes UB fatal.
if(FDI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g)
  add_link_options(-fsanitize=address,undefined)
endif()
