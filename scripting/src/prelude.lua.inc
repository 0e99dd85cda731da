R"LUA(
-- The scenario language's Lua side: constructors return tagged tables that the C++ loader
-- reads. Errors are raised at level 2 so they name the user's line.
local function tag(kind, t) t.__kind = kind; return t end
local function need_table(t, what)
  if type(t) ~= "table" then error(what .. ": expected a table {...}, got " .. type(t), 3) end
  return t
end
local function need_number(v, what)
  if type(v) ~= "number" then
    error(what .. ": expected a number, got " .. type(v) .. (type(v) == "string" and (' "' .. v .. '"') or ""), 3)
  end
  return v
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
  if type(h) == "table" then return tag("takeoff", h) end
  return tag("takeoff", { height = need_number(h or 1.0, "takeoff(height)") })
end
function go_to(t)
  t = need_table(t, "go_to")
  if t[1] ~= nil then t.at = { t[1], t[2], t[3] }; t[1], t[2], t[3] = nil, nil, nil end
  return tag("go_to", t)
end
function hold(d)
  if type(d) == "table" then return tag("hold", d) end
  return tag("hold", { duration = need_number(d, "hold(duration)") })
end
function land(t) return tag("land", need_table(t or {}, "land")) end

-- expectations. Lua 5.4 turns the results of < and > into booleans, so comparisons are
-- methods: max_drift("x"):below(0.05), separation_to_people():above(1.0).
local Signal = {}
Signal.__index = Signal
local function signal(id, label) return setmetatable({ __kind = "signal", id = id, label = label }, Signal) end
local function predicate(s, op, v, what)
  need_number(v, s.label .. ":" .. what)
  return tag("predicate", { signal = s.id, op = op, value = v, name = s.label .. " " .. op .. " " .. tostring(v) })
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

local function need_predicate(p, what)
  if type(p) ~= "table" or p.__kind ~= "predicate" then
    error(what .. ": expected a comparison such as separation_to_people():above(1.0)", 3)
  end
  return p
end
function always(p) need_predicate(p, "always"); return tag("always", { pred = p, name = "always(" .. p.name .. ")" }) end
function eventually(p) need_predicate(p, "eventually"); return tag("eventually", { pred = p, name = "eventually(" .. p.name .. ")" }) end
function no_collision() return tag("no_collision", { name = "no_collision()" }) end
function returned_to_start(tol)
  tol = need_number(tol or 0.5, "returned_to_start(tolerance)")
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
