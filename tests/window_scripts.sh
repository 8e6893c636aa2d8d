# The window scripts of every lab, shared by tests/window_check.sh (the lecturer's window,
# measured) and tests/window_sanitize.sh (the same runs under ThreadSanitizer and ASan):
# lab program | a script through its views and keys | the key that opens its heaviest view.
# Each opens the help (h h) and Lab 02's and 03's use the prepared state's words (view, step,
# method) to reach their two-methods steppers; Lab 03's goes down to h = 1e-7.
labs=(
  "lab01-sdf-modeling|space space y d y move:300,300 tab + c c h h|End"
  "lab02-ray-marching|space space end home g 5 enter y d y 1 move:300,300 2 tab view 2 step 14 method fixed h h|1"
  "lab03-gradient-normals|space space y d y move:300,300 tab tab tab end g 2 enter method forward - - - - space space h h|Up"
  "lab04-metaballs|space space g 200 enter y d y move:300,300 wheel:300,300,1 end tab h h|1"
  "lab05-marching-cubes|space space g 100 enter end y d y move:300,300 tab h h|Tab"
  "lab06-pruning|space space end y d y move:300,300 tab h h|Tab"
)
