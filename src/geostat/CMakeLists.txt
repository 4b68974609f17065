gmi_module(NAME geostat
  SOURCES trend.cpp variogram.cpp model.cpp fit.cpp kriging.cpp cv.cpp csv.cpp vector_exp.cpp
          quadratic_forms.cpp
  DEPS gmi::core Eigen3::Eigen)
