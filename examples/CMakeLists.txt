function(shoal_add_example name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE shoal::shoal shoal_warnings)
endfunction()

shoal_add_example(summation_density)
shoal_add_example(dam_break)
