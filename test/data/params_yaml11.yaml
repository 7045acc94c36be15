# Scalars in every form the YAML 1.1 resolver types differently from YAML 1.2 or from a naive
# reading. param_loader.test loads this file through rosparam (PyYAML) and through
# core::LoadParamFile, and the two trees must be equal.
bools:
  yes_word: yes
  off_word: Off
  upper: TRUE
  y_letter: y
ints:
  negative: -12
  hex: 0x1f
  octal: 017
  binary: 0b101
  separated: 1_000
  zero: 0
doubles:
  plain: 1.5
  signed_exponent: 1.0e-3
  leading_dot: .5
  trailing_dot: 3.
  negative: -0.4
strings:
  unsigned_exponent: 1e-3
  quoted_number: '5'
  quoted_bool: "true"
  word: map
  leading_zero_nine: 09
lists:
  mixed: [1, 2.5, -3]
  empty: []
nested:
  deeper:
    value: 7
