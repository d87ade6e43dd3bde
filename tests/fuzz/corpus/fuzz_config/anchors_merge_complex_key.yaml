a: &x {b: [1, 2.5, -3e4, .inf, .nan, ~]}
c: *x
d: {<<: *x, e: "s"}
? [k]
: v
