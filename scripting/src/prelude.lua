-- The scenario language's Lua side: constructors return tagged tables that the C++ loader
-- reads. Errors are raised at level 2 so they name the user's line.
local function tag(kind, t) t.__kind = kind; return t end
local function need_table(t, what)
  if type(t) ~= "table" then error(what .. ": expected a table {...}, got " .. type(t), 3) end
  return t
end
local function is_dist(v) return type(v) == "table" and v.__kind == "distribution" end
local function need_number(v, what)
  if type(v) ~= "number" and not is_dist(v) then
    error(what .. ": expected a number, got " .. type(v) .. (type(v) == "string" and (' "' .. v .. '"') or ""), 3)
  end
  return v
end

-- distributions: any number may be one; it is sampled from the run's seed when read
local function dist(t) t.__kind = "distribution"; return t end
local function plain(v, what)  -- a distribution's own arguments are plain numbers
  if type(v) ~= "number" then error(what .. ": expected numbers, got " .. type(v), 3) end
  return v
end
function uniform(a, b)
  plain(a, "uniform(a, b)"); plain(b, "uniform(a, b)")
  if b < a then error("uniform(a, b): needs a <= b, got " .. a .. ", " .. b, 2) end
  return dist { dist = "uniform", a = a, b = b }
end
function integer(a, b)
  plain(a, "integer(a, b)"); plain(b, "integer(a, b)")
  if b < a or a ~= math.floor(a) or b ~= math.floor(b) then error("integer(a, b): needs whole a <= b", 2) end
  return dist { dist = "integer", a = a, b = b }
end
function normal(mean, sd)
  plain(mean, "normal(mean, sd)"); plain(sd, "normal(mean, sd)")
  if sd < 0 then error("normal(mean, sd): sd must be >= 0", 2) end
  return dist { dist = "normal", mean = mean, sd = sd }
end
function truncnormal(mean, sd, lo, hi)
  for _, v in ipairs { mean, sd, lo, hi } do plain(v, "truncnormal(mean, sd, lo, hi)") end
  if sd < 0 or hi <= lo then error("truncnormal(mean, sd, lo, hi): needs sd >= 0 and lo < hi", 2) end
  return dist { dist = "truncnormal", mean = mean, sd = sd, lo = lo, hi = hi }
end
function choice(t)
  t = need_table(t, "choice")
  local values, weights = {}, {}
  for i, v in ipairs(t) do values[i] = plain(v, "choice{...}[" .. i .. "]") end
  if #values == 0 then error("choice{...}: needs at least one value", 2) end
  for i = 1, #values do
    local w = t.weights and t.weights[i] or 1
    if type(w) ~= "number" or w < 0 then error("choice{...}.weights[" .. i .. "]: expected a number >= 0", 2) end
    weights[i] = w
  end
  return dist { dist = "choice", values = values, weights = weights }
end

-- tunnel profiles and segments
function rectangle(t) return tag("rectangle", need_table(t or {}, "rectangle")) end
function horseshoe(t) return tag("horseshoe", need_table(t or {}, "horseshoe")) end
function circle(t) return tag("circle", need_table(t or {}, "circle")) end
function straight(length) return tag("straight", { length = need_number(length, "straight(length)") }) end
function bend(t) return tag("bend", need_table(t, "bend")) end
function slope(t) return tag("slope", need_table(t, "slope")) end
function gallery(t) return tag("gallery", need_table(t, "gallery")) end

-- mission steps. Each constructor hands its table to the C++ side (__adit_step), which
-- checks it at once, so a bad step names the line it is written on, and tags it with its
-- index. Inside a running mission function a step is a value: run(step) flies it.
local running_task  -- set by the scheduler below while a mission task runs
local unrun = {}     -- steps made inside a mission function and not yet run: step -> {task, name}
local function step(kind, t, name)
  local s = __adit_step(kind, t)
  s.__name = name
  if running_task then unrun[s] = running_task end
  return s
end
function takeoff(h)
  if type(h) == "table" and not is_dist(h) then return step("takeoff", h, "takeoff") end
  return step("takeoff", { height = need_number(h or 1.0, "takeoff(height)") }, "takeoff")
end
function go_to(t)
  t = need_table(t, "go_to")
  if t[1] ~= nil then t.at = { t[1], t[2], t[3] }; t[1], t[2], t[3] = nil, nil, nil end
  return step("go_to", t, "go_to")
end
function hold(d)
  if type(d) == "table" and not is_dist(d) then return step("hold", d, "hold") end
  return step("hold", { duration = need_number(d, "hold(duration)") }, "hold")
end
function land(t) return step("land", need_table(t or {}, "land"), "land") end
function yaw(t)
  if type(t) ~= "table" or is_dist(t) then t = { to = need_number(t, "yaw(heading)") } end
  return step("yaw", t, "yaw")
end
function look_around(t) return step("look_around", need_table(t or {}, "look_around"), "look_around") end
function autonomy(behaviour)
  if type(behaviour) == "table" then  -- autonomy { command = { ... }, ... }: a client process
    return step("autonomy", behaviour, "autonomy")
  end
  if type(behaviour) ~= "string" then
    error('autonomy(behaviour): expected a name such as "tunnel_inspection" or a table with a command, got '
          .. type(behaviour), 2)
  end
  return step("autonomy", { behaviour = behaviour }, "autonomy")
end

local function is_step(v)
  local tv = type(v)
  if tv == "function" then return true end
  if tv ~= "table" then return false end
  local k = v.__kind
  return v.__step ~= nil or k == "sequence" or k == "parallel" or k == "wait" or k == "wait_until"
end
local function need_steps(t, what)
  t = need_table(t, what)
  for i = 1, #t do
    if not is_step(t[i]) then
      error(what .. "{...}[" .. i .. "]: expected a mission step (takeoff, go_to, hold, yaw, look_around, " ..
            "wait, land, autonomy, sequence, parallel) or a function, got " .. type(t[i]), 3)
    end
    if running_task then unrun[t[i]] = nil end  -- runs as part of this one
  end
  return t
end
function sequence(t)
  local s = tag("sequence", need_steps(t, "sequence"))
  if running_task then unrun[s] = running_task end
  return s
end
function parallel(t)
  local s = tag("parallel", need_steps(t, "parallel"))
  if #s == 0 then error("parallel{...}: needs at least one branch", 2) end
  if running_task then unrun[s] = running_task end
  return s
end

-- ---- the mission runtime: tasks are coroutines over simulated time ----------------------
local tasks = {}        -- live tasks, in the order they were made (that order is the run order)
local now_t, tick_no, view = 0.0, 0, nil
local vehicle_task      -- the task whose vehicle step is flying
local pending           -- the vehicle step handed out this tick
local events            -- world events raised this tick
local root              -- the mission's own task
local event_defs = {}   -- at()/when() given while loading

local function spawn(fn, parent, label)
  local t = { co = coroutine.create(fn), parent = parent, children = 0, wait = false, label = label }
  tasks[#tasks + 1] = t
  if parent then parent.children = parent.children + 1 end
  return t
end

local exec
exec = function(s, level)
  local ts = type(s)
  if ts == "function" then s(); return end
  if ts ~= "table" then error("run(...): expected a mission step, got " .. ts, level) end
  unrun[s] = nil
  local k = s.__kind
  if k == "sequence" then
    for i = 1, #s do exec(s[i], level) end
  elseif k == "parallel" then
    local me = running_task
    for i = 1, #s do
      local branch = s[i]
      unrun[branch] = nil
      spawn(function() exec(branch, 2) end, me, "parallel branch " .. i)
    end
    coroutine.yield({ kind = "children" })
  elseif k == "wait" then
    coroutine.yield({ kind = "time", t = now_t + s.duration })
  elseif k == "wait_until" then
    return coroutine.yield({ kind = "cond", fn = s.fn, deadline = s.timeout and now_t + s.timeout })
  elseif s.__step ~= nil then
    coroutine.yield({ kind = "step", step = s })
  else
    error("run(...): expected a mission step, got a table", level)
  end
end

function run(...)
  if not running_task then
    error("run(...) flies steps from inside a mission function; in mission { } list the steps themselves", 2)
  end
  for i = 1, select("#", ...) do exec((select(i, ...)), 3) end
end

local function plain_duration(d, what)
  if type(d) ~= "number" or d ~= d or d < 0 or d == math.huge then
    error(what .. ": expected a duration in seconds >= 0, got " .. tostring(d), 3)
  end
  return d
end
function wait(d)
  if is_dist(d) and not running_task then return tag("wait", { duration = d }) end
  d = plain_duration(d, "wait(seconds)")
  if running_task then coroutine.yield({ kind = "time", t = now_t + d }); return end
  return tag("wait", { duration = d })
end
-- delay(t): a wait as a step value, also inside mission functions (where wait(t) waits at
-- once), e.g. run(sequence { go_to{...}, delay(2), land() }).
function delay(d)
  if is_dist(d) and not running_task then return tag("wait", { duration = d }) end
  return tag("wait", { duration = plain_duration(d, "delay(seconds)") })
end
function wait_until(fn, timeout)
  if type(fn) ~= "function" then error("wait_until(condition, timeout): the condition must be a function", 2) end
  if timeout ~= nil then plain_duration(timeout, "wait_until(condition, timeout)") end
  if running_task then return coroutine.yield({ kind = "cond", fn = fn, deadline = timeout and now_t + timeout }) end
  return tag("wait_until", { fn = fn, timeout = timeout })
end

-- world events, from mission functions, at() and when()
local function need_running(what)
  if not running_task then
    error(what .. " changes the world while the mission runs: call it from a mission function, at() or when()", 3)
  end
end
local function raise(e) events = events or {}; events[#events + 1] = e end
local function need_name(name, set, what, kinds)
  if type(name) ~= "string" then error(what .. ": expected the name of " .. kinds .. ", got " .. type(name), 3) end
  if not set[name] then
    local list = {}
    for n in pairs(set) do list[#list + 1] = n end
    table.sort(list)
    error(what .. ': no ' .. kinds .. ' named "' .. name .. '"' .. __adit_did_you_mean(name, list) ..
          (#list > 0 and ("; there are: " .. table.concat(list, ", ")) or "; the scenario has none"), 3)
  end
end
function start(name)
  need_running("start(name)")
  need_name(name, __adit_names.actors, "start(name)", "person or forklift")
  raise({ kind = "start", name = name })
end
function stop(name)
  need_running("stop(name)")
  need_name(name, __adit_names.actors, "stop(name)", "person or forklift")
  raise({ kind = "stop", name = name })
end
function fan_on(name, speed)
  need_running("fan_on(name)")
  need_name(name, __adit_names.fans, "fan_on(name, speed)", "fan")
  if speed ~= nil and (type(speed) ~= "number" or speed < 0 or speed ~= speed) then
    error("fan_on(name, speed): speed must be a number >= 0 (m/s at the reference distance)", 2)
  end
  raise({ kind = "fan", name = name, on = true, speed = speed })
end
function fan_off(name)
  need_running("fan_off(name)")
  need_name(name, __adit_names.fans, "fan_off(name)", "fan")
  raise({ kind = "fan", name = name, on = false })
end
function truth()
  if not view then error("truth() is the simulated ground truth while the mission runs", 2) end
  return view
end
function now() return now_t end

function at(t, fn)
  if running_task then error("at(time, action) is declared while the scenario loads, not from a mission function", 2) end
  if type(t) ~= "number" or t < 0 then error("at(time, action): time must be a number of seconds >= 0", 2) end
  if type(fn) ~= "function" then error("at(time, action): the action must be a function", 2) end
  event_defs[#event_defs + 1] = { at = t, fn = fn, label = "at(" .. t .. ")" }
end
function when(cond, fn)
  if running_task then error("when(condition, action) is declared while the scenario loads, not from a mission function", 2) end
  if type(cond) ~= "function" then error("when(condition, action): the condition must be a function", 2) end
  if type(fn) ~= "function" then error("when(condition, action): the action must be a function", 2) end
  event_defs[#event_defs + 1] = { cond = cond, fn = fn, label = "when(...)" }
end

local function ready(t)
  local w = t.wait
  if w == false then return true end
  if w.kind == "time" then return t.last_tick ~= tick_no and now_t >= w.t - 1e-9 end
  if w.kind == "cond" then
    if t.last_tick == tick_no then return false end
    running_task = t
    local ok = w.fn(view)
    running_task = nil
    if ok then w.result = true; return true end
    if w.deadline and now_t >= w.deadline - 1e-9 then w.result = false; return true end
    return false
  end
  if w.kind == "children" then return t.children == 0 end
  return false  -- a vehicle step: released when it has flown
end

local function resume(t)
  t.last_tick = tick_no
  local arg = t.wait and t.wait.result
  t.wait = nil
  running_task = t
  local ok, w = coroutine.resume(t.co, arg)
  running_task = nil
  if not ok then error(w, 0) end
  if coroutine.status(t.co) == "dead" then
    t.dead = true
    for s, owner in pairs(unrun) do
      if owner == t then
        error((s.__where or "mission") .. ": " .. (s.__name or s.__kind or "a step") ..
              " was made in a mission function but never flown; write run(" .. (s.__name or "step") .. "{...})", 0)
      end
    end
    if t.parent then t.parent.children = t.parent.children - 1 end
    return
  end
  if type(w) ~= "table" or w.kind == nil then
    error((t.label or "mission") .. ": a mission function yielded by itself; use wait(seconds) or wait_until(condition)", 0)
  end
  t.wait = w
  if w.kind == "step" then
    if vehicle_task ~= nil or pending ~= nil then
      local busy = pending or vehicle_task.wait.step
      error((w.step.__where or "mission") .. ": " .. w.step.__name .. " wants the vehicle while " .. busy.__name ..
            " (" .. (busy.__where or "?") .. ") is still flying: parallel branches may not both fly the vehicle", 0)
    end
    vehicle_task, pending = t, w.step
  end
end

function __adit_begin(mission)
  root = spawn(function() exec(mission, 2) end, nil, "mission")
  for _, e in ipairs(event_defs) do
    if e.at then spawn(function() wait(e.at); e.fn() end, nil, e.label)
    else spawn(function() wait_until(e.cond); e.fn() end, nil, e.label) end
  end
end

-- One scheduler step at simulated time v.time. Returns the index of a vehicle step to start
-- (or nil), whether the mission has ended, the next time a task wakes (or nil), whether a
-- task polls a condition, and the world events raised.
function __adit_tick(v, step_done)
  view, now_t, tick_no = v, v.time, tick_no + 1
  pending, events = nil, nil
  if step_done and vehicle_task then vehicle_task.wait = false; vehicle_task = nil end
  local again = true
  while again do
    again = false
    for i = 1, #tasks do
      local t = tasks[i]
      if not t.dead and ready(t) then resume(t); again = true end
    end
  end
  local live, wake, poll = {}, nil, false
  for i = 1, #tasks do
    local t = tasks[i]
    if not t.dead then
      live[#live + 1] = t
      local w = t.wait
      if w and w.kind == "time" then wake = (wake == nil or w.t < wake) and w.t or wake end
      if w and w.kind == "cond" then
        poll = true
        if w.deadline then wake = (wake == nil or w.deadline < wake) and w.deadline or wake end
      end
    end
  end
  tasks = live
  return pending and pending.__step, root.dead == true, wake, poll, events
end

-- expectations. Lua 5.4 turns the results of < and > into booleans, so comparisons are
-- methods: max_drift("x"):below(0.05), separation_to_people():above(1.0).
local Signal = {}
Signal.__index = Signal
local function no_operator(a, b)
  local s = getmetatable(a) == Signal and a or b
  error(s.label .. " compared with an operator: Lua turns the result of < and > into true or false, so write " ..
        s.label .. ":above(x), :below(x), :at_least(x) or :at_most(x)", 2)
end
Signal.__lt = no_operator
Signal.__le = no_operator
local function signal(id, label, arg)
  return setmetatable({ __kind = "signal", id = id, label = label, arg = arg }, Signal)
end
local function predicate(s, op, v, what)
  if type(v) ~= "number" then error(s.label .. ":" .. what .. ": expected a number", 3) end
  return tag("predicate", { signal = s.id, arg = s.arg, op = op, value = v, name = s.label .. " " .. op .. " " .. tostring(v) })
end
function Signal:below(v) return predicate(self, "<", v, "below") end
function Signal:at_most(v) return predicate(self, "<=", v, "at_most") end
function Signal:above(v) return predicate(self, ">", v, "above") end
function Signal:at_least(v) return predicate(self, ">=", v, "at_least") end

function max_drift(axis)
  axis = axis or "xy"
  if axis ~= "x" and axis ~= "y" and axis ~= "z" and axis ~= "xy" then
    error('max_drift(axis): axis must be "x", "y", "z" or "xy", got ' .. tostring(axis), 2)
  end
  return signal("max_drift_" .. axis, 'max_drift("' .. axis .. '")')
end
function collisions() return signal("collisions", "collisions()") end
function separation_to_people() return signal("separation_to_people", "separation_to_people()") end
function distance_from_start() return signal("distance_from_start", "distance_from_start()") end
function battery_used() return signal("battery_used_pct", "battery_used()") end
function battery_left() return signal("battery_left_pct", "battery_left()") end
function altitude() return signal("altitude", "altitude()") end
function speed() return signal("speed", "speed()") end
function sim_time() return signal("sim_time", "sim_time()") end
function face_coverage() return signal("face_coverage", "face_coverage()") end
function intrinsic_drift() return signal("intrinsic_drift", "intrinsic_drift()") end
function mapped_fraction(name)
  if type(name) ~= "string" then error("mapped_fraction(name): expected the name of a prop, got " .. type(name), 2) end
  return signal("mapped_fraction", 'mapped_fraction("' .. name .. '")', name)
end

local checks = {}  -- user check functions, by index (C++ calls them through __adit_check)
local function user_check(fn, name, what)
  if type(name) ~= "string" or name == "" then
    error(what .. "(function, name): a user check needs a name for the report, e.g. " .. what ..
          '(function(s) return s.z < 3 end, "below the crown")', 3)
  end
  checks[#checks + 1] = fn
  return { __kind = "predicate", check = #checks, name = name }
end
local function need_predicate(p, what, name)
  if type(p) == "function" then return user_check(p, name, what) end
  if type(p) ~= "table" or p.__kind ~= "predicate" then
    error(what .. ": expected a comparison such as separation_to_people():above(1.0), state \"Inspection\" " ..
          "or a function(s) ... end with a name", 3)
  end
  return p
end
function always(p, name) p = need_predicate(p, "always", name); return tag("always", { pred = p, name = "always(" .. p.name .. ")" }) end
function eventually(p, name) p = need_predicate(p, "eventually", name); return tag("eventually", { pred = p, name = "eventually(" .. p.name .. ")" }) end
function never(p, name) p = need_predicate(p, "never", name); return tag("never", { pred = p, name = "never(" .. p.name .. ")" }) end
function within(t, p, name)
  if type(t) ~= "number" or t < 0 then error("within(seconds, condition): seconds must be a number >= 0", 2) end
  p = need_predicate(p, "within", name)
  return tag("within", { seconds = t, pred = p, name = "within(" .. t .. ", " .. p.name .. ")" })
end
function check(name, fn)
  if type(name) ~= "string" or type(fn) ~= "function" then
    error('check(name, function): e.g. check("landed upright", function(s) return s.landed end)', 2)
  end
  return user_check(fn, name, "check")
end
function state(name)
  if type(name) ~= "string" then error('state "Name": expected a state name such as state "Inspection"', 2) end
  return tag("predicate", { signal = "state", arg = name, op = ">=", value = 1, name = 'state "' .. name .. '"' })
end
function __adit_check(i, v)
  local ok, actual = checks[i](v)
  if type(ok) ~= "boolean" then
    error("user check returned " .. type(ok) .. "; it must return true or false (and, if you like, a number)", 0)
  end
  if actual ~= nil and type(actual) ~= "number" then actual = tostring(actual) end
  return ok, actual
end

-- requirements on the sampled values: a draw that breaks one is redrawn (whole scenario)
function require(cond, reason)
  if type(cond) == "string" and reason == nil then return __adit_module(cond) end
  if type(reason) ~= "string" then
    error('require(condition, reason): give the reason, e.g. require(a > b, "walkers start apart")', 2)
  end
  if type(cond) == "function" then cond = cond() end
  if type(cond) ~= "boolean" then error("require(condition, reason): the condition must be true or false", 2) end
  __adit_require(cond, reason)
end

-- a point sampled in a region: point_in { min = {x, y, z}, max = {x, y, z} } (z optional)
function point_in(t)
  t = need_table(t, "point_in")
  local lo, hi = t.min, t.max
  if type(lo) ~= "table" or type(hi) ~= "table" or #lo ~= #hi or (#lo ~= 2 and #lo ~= 3) then
    error("point_in{min = {x, y[, z]}, max = {x, y[, z]}}: expected two corners of the same size", 2)
  end
  local p = {}
  for i = 1, #lo do
    plain(lo[i], "point_in.min[" .. i .. "]"); plain(hi[i], "point_in.max[" .. i .. "]")
    if hi[i] < lo[i] then error("point_in: max[" .. i .. "] is below min[" .. i .. "]", 2) end
    p[i] = uniform(lo[i], hi[i])
  end
  return p
end

function states_in_order(t)
  t = need_table(t, "states_in_order")
  local names = {}
  for i, v in ipairs(t) do
    if type(v) ~= "string" then error("states_in_order{...}[" .. i .. "]: expected a state name", 2) end
    names[i] = v
  end
  if #names == 0 then error("states_in_order{...}: needs at least one state name", 2) end
  return tag("states_in_order", { states = names, name = "states_in_order{" .. table.concat(names, ", ") .. "}" })
end
function no_collision() return tag("no_collision", { name = "no_collision()" }) end
function no_crash() return tag("no_crash", { name = "no_crash()" }) end
function returned_to_start(tol)
  tol = tol or 0.5
  if type(tol) ~= "number" then error("returned_to_start(tolerance): expected a number", 2) end
  return tag("returned_to_start", { tolerance = tol, name = "returned_to_start(" .. tostring(tol) .. ")" })
end

function __adit_merge(base, over)
  for k, v in pairs(over) do
    if type(v) == "table" and type(base[k]) == "table" and v[1] == nil then __adit_merge(base[k], v)
    else base[k] = v end
  end
  return base
end
