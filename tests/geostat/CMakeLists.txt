gmi_test(NAME gmi_geostat_tests
  SOURCES oracle_test.cpp properties_test.cpp degenerate_test.cpp csv_test.cpp loo_test.cpp hostile_test.cpp
  DEPS gmi::geostat nlohmann_json::nlohmann_json
  LABELS geostat)

# The CLI through CTest: results on an oracle case and the error messages for bad input.
set(oracle_2d ${PROJECT_SOURCE_DIR}/../shared/oracle/cases/case2d_a)
set(geodata ${PROJECT_SOURCE_DIR}/tests/data/geostat)
function(gmi_geostat_cli name rc match)
  add_test(NAME geostat_cli_${name}
           COMMAND ${CMAKE_COMMAND} -DGMI=$<TARGET_FILE:gmi> "-DARGS=${ARGN}" -DRC=${rc}
                   "-DMATCH=${match}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
  set_tests_properties(geostat_cli_${name} PROPERTIES LABELS "geostat;cli")
endfunction()
if(TARGET gmi)
  # Plain CSV on stdout (the header line first), the summary on stderr (captured after stdout).
  gmi_geostat_cli(variogram 0 "^u,lower,upper,center,np,mean_dist,gamma\n1,0,.*\n10,0.5524241685767[0-9]*,0.6138046317519[0-9]*,0.5831144001643[0-9]*,43,.*# n=30 D=2 h_max=1.22760926350395"
                  geostat variogram ${oracle_2d}/points.csv)
  gmi_geostat_cli(variogram_json 0 "\"np\": 43"
                  geostat variogram ${oracle_2d}/points.csv --json)
  gmi_geostat_cli(fit_auto_p 0 "^model,p,theta0,theta1,theta2,cressie_objective,loo_rmse_twostep_refit,selected\n.*\nStb2,2,0\\.00070407[0-9]*,0\\.079092[0-9]*,0\\.471529[0-9]*,7\\.78860373748[0-9]*,[0-9.e-]+,1\n"
                  geostat fit ${oracle_2d}/points.csv --p auto)
  gmi_geostat_cli(fit_fixed_json 0 "\"model\": \"Sph\",\n  \"p\": 0\\.?0?,\n  \"theta\": \\[\n    0\\.?0?,\n    0\\.0839115"
                  geostat fit ${oracle_2d}/points.csv --p sph --json)
  gmi_geostat_cli(krige_theta 0 "\n1,0\\.72408329031142[0-9]*,0\\.2839208214328[0-9]*,0\\.883151400448868[0-9]*,0\\.97020751627604[0-9]*,0,1,0\n2,[^\n]*,1\\.11009081466156[0-9]*,0\\.000976194325522[0-9]*,0\\.8893947350503[0-9]*,-0\\.0001116679167"
                  geostat krige ${oracle_2d}/points.csv --query ${oracle_2d}/query.csv --p 2
                  --theta 0.00070407725410566316,0.079092576178215301,0.4715299361205143)
  gmi_geostat_cli(krige_universal_weights 0 "lagrange2,w1,w2,.*,w30\n1,[^\n]*,0\\.9702075162760[0-9]*,0,1,"
                  geostat krige ${oracle_2d}/points.csv --query ${oracle_2d}/query.csv --universal --weights
                  --p sph --theta 0,0.083911501266901875,1.2276092635039564)
  gmi_geostat_cli(cv 0 "rmse_twostep_refit=0\\.074936661363[0-9]*\n# rmse_twostep_fixedtrend=0\\.07278772365[0-9]*\n# rmse_uk=0\\.07208350030[0-9]*"
                  geostat cv ${oracle_2d}/points.csv --p sph --theta 0,0.083911501266901875,1.2276092635039564)
  gmi_geostat_cli(help_has_examples 0 "Example: gmi geostat krige points.csv --query q.csv"
                  geostat krige --help)
  gmi_geostat_cli(bad_csv_ragged 1 "^gmi: error: [^\n]*ragged\\.csv:4: ragged row: 2 fields, the header has 3\n$"
                  geostat variogram ${geodata}/ragged.csv)
  gmi_geostat_cli(bad_csv_number 1 "not_a_number\\.csv:3: not a finite number in column 'value': 'abc'"
                  geostat fit ${geodata}/not_a_number.csv)
  gmi_geostat_cli(bad_csv_no_header 1 "no_header\\.csv:1: missing header"
                  geostat cv ${geodata}/no_header.csv)
  gmi_geostat_cli(bad_query_dim 1 "query_wrong_dim\\.csv:1: wrong header: 1 columns, the points have D = 2"
                  geostat krige ${oracle_2d}/points.csv --query ${geodata}/query_wrong_dim.csv)
  gmi_geostat_cli(duplicate_points 1 "duplicate points: rows 0 and 4 \\(0-based\\)"
                  geostat krige ${geodata}/duplicate.csv --query ${geodata}/query.csv --p sph --theta 0,1,1)
  gmi_geostat_cli(bad_theta 1 "--theta: expected 3 numbers theta0,theta1,theta2, got 2"
                  geostat krige ${oracle_2d}/points.csv --query ${oracle_2d}/query.csv --p 1 --theta 1,2)
  # Issue 12: bounded counts said plainly, NaN options refused, huge values refused not printed as
  # inf, a shifted square is not degenerate.
  gmi_geostat_cli(bins_zero 2 "--bins: Value 0 not in range 1 to 10000"
                  geostat variogram ${oracle_2d}/points.csv --bins 0)
  gmi_geostat_cli(p_nan 1 "^gmi: error: --p: "
                  geostat fit ${oracle_2d}/points.csv --p nan)
  gmi_geostat_cli(huge_values 1 "^gmi: error: variogram: the semivariance of bin [0-9]+ overflows a double"
                  geostat variogram ${geodata}/huge_values.csv)
  gmi_geostat_cli(shifted_square 0 "^model,p,theta0,theta1,theta2,cressie_objective\n"
                  geostat fit ${geodata}/shifted_1e8.csv --p 1.5)
  gmi_geostat_cli(usage_error 2 "'gaussian' is not a variogram exponent"
                  geostat fit ${oracle_2d}/points.csv --p gaussian)
  gmi_geostat_cli(usage_error_p_zero 2 "p must be in .0, 2.*use sph for the spherical model"
                  geostat fit ${oracle_2d}/points.csv --p 0)
endif()

# Allocation-free query path: the kriging sources compiled into the test with Eigen's runtime
# malloc check (and assertions on, also in Release).
gmi_test(NAME gmi_geostat_alloc_tests
  SOURCES alloc_test.cpp
          ${PROJECT_SOURCE_DIR}/src/geostat/kriging.cpp
          ${PROJECT_SOURCE_DIR}/src/geostat/model.cpp
          ${PROJECT_SOURCE_DIR}/src/geostat/trend.cpp
          ${PROJECT_SOURCE_DIR}/src/geostat/variogram.cpp
  DEPS gmi::core Eigen3::Eigen
  LABELS geostat)
target_compile_definitions(gmi_geostat_alloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(gmi_geostat_alloc_tests PRIVATE -UNDEBUG)
