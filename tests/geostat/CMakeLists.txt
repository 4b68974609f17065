gmi_test(NAME gmi_geostat_tests
  SOURCES oracle_test.cpp properties_test.cpp degenerate_test.cpp csv_test.cpp loo_test.cpp hostile_test.cpp
          batch_test.cpp factored_kriging_test.cpp
  DEPS gmi::geostat nlohmann_json::nlohmann_json
  LABELS geostat)
# The batch kriging again on the baseline instruction set (GMI_NO_AVX2: the fallbacks of the AVX2
# kernels, src/geostat/quadratic_forms.cpp and vector_exp.cpp).
if(TARGET gmi_geostat_tests)
  add_test(NAME gmi_geostat_tests_no_avx2
           COMMAND gmi_geostat_tests --gtest_color=no --gtest_filter=KrigingBatch*:FactoredKriging*:GeostatOracle.TwoStepAndUniversalKrigingAtQueries)
  set_tests_properties(gmi_geostat_tests_no_avx2 PROPERTIES LABELS geostat ENVIRONMENT GMI_NO_AVX2=1)
endif()

# The CLI through CTest: results on an oracle case and the error messages for bad input. The
# regex comes last: an unbalanced "[" in it would swallow the arguments after it.
set(oracle_2d ${PROJECT_SOURCE_DIR}/../shared/oracle/cases/case2d_a)
set(geodata ${PROJECT_SOURCE_DIR}/tests/data/geostat)
if(TARGET gmi)
  # Plain CSV on stdout (the header line first), the summary on stderr (captured after stdout).
  gmi_cli_test(NAME geostat_cli_variogram LABELS geostat RC 0
               ARGS geostat variogram ${oracle_2d}/points.csv
               OUTPUT_RE "^u,lower,upper,center,np,mean_dist,gamma\n1,0,.*\n10,0.5524241685767[0-9]*,0.6138046317519[0-9]*,0.5831144001643[0-9]*,43,.*# n=30 D=2 h_max=1.22760926350395")
  gmi_cli_test(NAME geostat_cli_variogram_json LABELS geostat RC 0
               ARGS geostat variogram ${oracle_2d}/points.csv --json
               OUTPUT_RE "\"np\": 43")
  gmi_cli_test(NAME geostat_cli_fit_auto_p LABELS geostat RC 0
               ARGS geostat fit ${oracle_2d}/points.csv --p auto
               OUTPUT_RE "^model,p,theta0,theta1,theta2,cressie_objective,loo_rmse_twostep_refit,selected\n.*\nStb2,2,0\\.00070407[0-9]*,0\\.079092[0-9]*,0\\.471529[0-9]*,7\\.78860373748[0-9]*,[0-9.e-]+,1\n")
  gmi_cli_test(NAME geostat_cli_fit_fixed_json LABELS geostat RC 0
               ARGS geostat fit ${oracle_2d}/points.csv --p sph --json
               OUTPUT_RE "\"model\": \"Sph\",\n  \"p\": 0\\.?0?,\n  \"theta\": \\[\n    0\\.?0?,\n    0\\.0839115")
  # Default columns: no multipliers; the coordinates as the query file wrote them; exact at a
  # sample (query 1 is sample 1).
  gmi_cli_test(NAME geostat_cli_krige_columns LABELS geostat RC 0
               ARGS geostat krige ${oracle_2d}/points.csv --query ${oracle_2d}/query.csv --p 2 --theta 0.00070407725410566316,0.079092576178215301,0.4715299361205143
               OUTPUT_RE "^k,c1,c2,trend,prediction,variance,reliability\n1,0\\.724083290311424,0\\.2839208214328035,0\\.883151400448868[0-9]*,0\\.97020751627604[0-9]*,0,1\n2,")
  gmi_cli_test(NAME geostat_cli_krige_theta LABELS geostat RC 0
               ARGS geostat krige ${oracle_2d}/points.csv --query ${oracle_2d}/query.csv --multipliers --p 2 --theta 0.00070407725410566316,0.079092576178215301,0.4715299361205143
               OUTPUT_RE "\n1,0\\.72408329031142[0-9]*,0\\.2839208214328[0-9]*,0\\.883151400448868[0-9]*,0\\.97020751627604[0-9]*,0,1,0\n2,[^\n]*,1\\.11009081466156[0-9]*,0\\.000976194325522[0-9]*,0\\.8893947350503[0-9]*,-0\\.0001116679167")
  gmi_cli_test(NAME geostat_cli_krige_universal_weights LABELS geostat RC 0
               ARGS geostat krige ${oracle_2d}/points.csv --query ${oracle_2d}/query.csv --universal --weights --p sph --theta 0,0.083911501266901875,1.2276092635039564
               OUTPUT_RE "lagrange2,w1,w2,.*,w30\n1,[^\n]*,0\\.9702075162760[0-9]*,0,1,")
  gmi_cli_test(NAME geostat_cli_cv LABELS geostat RC 0
               ARGS geostat cv ${oracle_2d}/points.csv --p sph --theta 0,0.083911501266901875,1.2276092635039564
               OUTPUT_RE "rmse_twostep_refit=0\\.074936661363[0-9]*\n# rmse_twostep_fixedtrend=0\\.07278772365[0-9]*\n# rmse_uk=0\\.07208350030[0-9]*")
  gmi_cli_test(NAME geostat_cli_help_has_examples LABELS geostat RC 0
               ARGS geostat krige --help
               OUTPUT_RE "Example: gmi geostat krige points.csv --query q.csv")
  gmi_cli_test(NAME geostat_cli_bad_csv_ragged LABELS geostat RC 1
               ARGS geostat variogram ${geodata}/ragged.csv
               OUTPUT_RE "^gmi: error: [^\n]*ragged\\.csv:4: ragged row: 2 fields, the header has 3\n$")
  gmi_cli_test(NAME geostat_cli_bad_csv_number LABELS geostat RC 1
               ARGS geostat fit ${geodata}/not_a_number.csv
               OUTPUT_RE "not_a_number\\.csv:3: not a finite number in column 'value': 'abc'")
  gmi_cli_test(NAME geostat_cli_bad_csv_no_header LABELS geostat RC 1
               ARGS geostat cv ${geodata}/no_header.csv
               OUTPUT_RE "no_header\\.csv:1: missing header")
  gmi_cli_test(NAME geostat_cli_bad_query_dim LABELS geostat RC 1
               ARGS geostat krige ${oracle_2d}/points.csv --query ${geodata}/query_wrong_dim.csv
               OUTPUT_RE "query_wrong_dim\\.csv:1: wrong header: 1 columns, the points have D = 2")
  gmi_cli_test(NAME geostat_cli_duplicate_points LABELS geostat RC 1
               ARGS geostat krige ${geodata}/duplicate.csv --query ${geodata}/query.csv --p sph --theta 0,1,1
               OUTPUT_RE "duplicate points: rows 0 and 4 \\(0-based\\)")
  gmi_cli_test(NAME geostat_cli_bad_theta LABELS geostat RC 1
               ARGS geostat krige ${oracle_2d}/points.csv --query ${oracle_2d}/query.csv --p 1 --theta 1,2
               OUTPUT_RE "--theta: expected 3 numbers theta0,theta1,theta2, got 2")
  # Issue 12: bounded counts said plainly, NaN options refused, huge values refused not printed as
  # inf, a shifted square is not degenerate.
  gmi_cli_test(NAME geostat_cli_bins_zero LABELS geostat RC 2
               ARGS geostat variogram ${oracle_2d}/points.csv --bins 0
               OUTPUT_RE "--bins: Value 0 not in range 1 to 10000")
  gmi_cli_test(NAME geostat_cli_p_nan LABELS geostat RC 2
               ARGS geostat fit ${oracle_2d}/points.csv --p nan
               OUTPUT_RE "^gmi: --p: the stable exponent p must be in \\(0, 2\\], got nan")
  gmi_cli_test(NAME geostat_cli_huge_values LABELS geostat RC 1
               ARGS geostat variogram ${geodata}/huge_values.csv
               OUTPUT_RE "^gmi: error: variogram: the semivariance of bin [0-9]+ overflows a double")
  # Issue 24, item 9: coordinates near 1e300 crashed variogram, fit and cv (exit 139); refused
  # naming the file, line and column. Within +-1e150 they work.
  foreach(cmd variogram fit cv)
    gmi_cli_test(NAME geostat_cli_coordinates_1e300_${cmd} LABELS geostat RC 1 STDERR_ONE_LINE
                 STDOUT_EMPTY ARGS geostat ${cmd} ${geodata}/coords_1e300.csv
                 STDERR_RE "^gmi: error: [^\n]*coords_1e300[.]csv:2: column 'x' = 1e[+]300: coordinates must be within [+]-1e150")
  endforeach()
  gmi_cli_test(NAME geostat_cli_coordinates_1e149 LABELS geostat RC 0
               ARGS geostat fit ${geodata}/coords_1e149.csv --p 1.5
               OUTPUT_RE "^model,p,theta0,theta1,theta2,cressie_objective\nStb1[.]5,1[.]5,")
  gmi_cli_test(NAME geostat_cli_shifted_square LABELS geostat RC 0
               ARGS geostat fit ${geodata}/shifted_1e8.csv --p 1.5
               OUTPUT_RE "^model,p,theta0,theta1,theta2,cressie_objective\n")
  gmi_cli_test(NAME geostat_cli_usage_error LABELS geostat RC 2
               ARGS geostat fit ${oracle_2d}/points.csv --p gaussian
               OUTPUT_RE "'gaussian' is not a variogram exponent")
  gmi_cli_test(NAME geostat_cli_usage_error_p_zero LABELS geostat RC 2
               ARGS geostat fit ${oracle_2d}/points.csv --p 0
               OUTPUT_RE "p must be in .0, 2.*use sph for the spherical model")
endif()

# Allocation-free query path: every heap allocation inside the guarded region is counted
# (ALLOC_COUNTER: Release tree only).
gmi_test(NAME gmi_geostat_alloc_tests SOURCES alloc_test.cpp DEPS gmi::geostat LABELS geostat
         ALLOC_COUNTER)
