-- Tutorial 4: missions as code. Steps run in sequence; parallel{} runs branches at once;
-- a function is a step that may wait on simulated time; at() and when() change the world.
scenario { name = "tutorial_functions", duration = 120 }

tunnel { profile = rectangle { width = 5, height = 4 }, segments = { straight(30) }, dead_end = true }
-- A worker who waits at the far end until the scenario starts them; a ventilation fan, off.
person { name = "worker", path = { {20, 1.8}, {3, 1.8} }, speed = 1.0, mode = "once", wait_for_start = true }
fan { name = "vent", at = {25, 0, 1.5}, toward = {-1, 0, 0}, speed = 2.0, on = false }

drone { vehicle = vehicle "prototype_v1", start = {1, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }

-- World events: the worker starts walking once the drone is past x = 6; the fan runs from
-- t = 20 s at 1.5 m/s.
when(function(s) return s.x > 6 end, function() start("worker") end)
at(20, function() fan_on("vent", 1.5) end)

local survey_points = { {8, -1}, {8, 1}, {12, 1}, {12, -1} }

-- A mission function: run() flies steps, wait() lets simulated time pass.
local function survey()
  for _, p in ipairs(survey_points) do
    run(go_to { p[1], p[2], 1.3, speed = 0.7 })
    run(yaw(90), yaw(0))  -- look at the left wall and back
  end
end

local worker_seen_at
mission {
  takeoff(1.3),
  parallel {
    survey,
    -- a branch that only watches: it never flies the vehicle, so it may run beside survey
    function()
      worker_seen_at = wait_until(function(s) return s.separation < 6 end, 90) and now()
    end,
  },
  look_around { rate = 45 },
  wait(2),                 -- hover in place for 2 s
  go_to { 1, 0, 1.3, speed = 0.7 },
  land(),
}

expect {
  no_collision(),
  states_in_order { "Takeoff", "GoTo", "Yaw", "LookAround", "Land", "Landed" },
  check("the worker came within 6 m", function() return worker_seen_at ~= nil, worker_seen_at end),
  returned_to_start(0.3),
}
