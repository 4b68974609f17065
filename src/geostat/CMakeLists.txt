# Unity batches of 6 in this order: kriging.cpp (the heaviest Eigen code) opens the second batch,
# so that the two batches compile side by side instead of one long first batch.
gmi_module(NAME geostat
  SOURCES trend.cpp variogram.cpp model.cpp fit.cpp cv.cpp csv.cpp kriging.cpp vector_exp.cpp
          quadratic_forms.cpp factored_kriging.cpp
  DEPS gmi::core Eigen3::Eigen)
