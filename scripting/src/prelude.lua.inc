R"LUA(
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

-- mission steps
function takeoff(h)
  if type(h) == "table" and not is_dist(h) then return tag("takeoff", h) end
  return tag("takeoff", { height = need_number(h or 1.0, "takeoff(height)") })
end
function go_to(t)
  t = need_table(t, "go_to")
  if t[1] ~= nil then t.at = { t[1], t[2], t[3] }; t[1], t[2], t[3] = nil, nil, nil end
  return tag("go_to", t)
end
function hold(d)
  if type(d) == "table" and not is_dist(d) then return tag("hold", d) end
  return tag("hold", { duration = need_number(d, "hold(duration)") })
end
function land(t) return tag("land", need_table(t or {}, "land")) end
function autonomy(behaviour)
  if type(behaviour) ~= "string" then
    error('autonomy(behaviour): expected a name such as "tunnel_inspection", got ' .. type(behaviour), 2)
  end
  return tag("autonomy", { behaviour = behaviour })
end

-- expectations. Lua 5.4 turns the results of < and > into booleans, so comparisons are
-- methods: max_drift("x"):below(0.05), separation_to_people():above(1.0).
local Signal = {}
Signal.__index = Signal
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
function altitude() return signal("altitude", "altitude()") end
function speed() return signal("speed", "speed()") end
function sim_time() return signal("sim_time", "sim_time()") end
function face_coverage() return signal("face_coverage", "face_coverage()") end
function mapped_fraction(name)
  if type(name) ~= "string" then error("mapped_fraction(name): expected the name of a prop, got " .. type(name), 2) end
  return signal("mapped_fraction", 'mapped_fraction("' .. name .. '")', name)
end

local function need_predicate(p, what)
  if type(p) ~= "table" or p.__kind ~= "predicate" then
    error(what .. ": expected a comparison such as separation_to_people():above(1.0)", 3)
  end
  return p
end
function always(p) need_predicate(p, "always"); return tag("always", { pred = p, name = "always(" .. p.name .. ")" }) end
function eventually(p) need_predicate(p, "eventually"); return tag("eventually", { pred = p, name = "eventually(" .. p.name .. ")" }) end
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
)LUA"
