-- golden: check
-- exit: 2
-- message: client_program_missing.lua:8: autonomy.command[1]: 'no_such_planner_xyz' is not a program on PATH
scenario { name = "golden", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission {
  autonomy {
    command = { "no_such_planner_xyz", "--fast" },
  },
}
