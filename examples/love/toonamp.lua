-- toonamp.lua: libtoonamp through LuaJIT's FFI, over the C API in toonamp/toonamp_c.h.
--
-- The declarations come from the header itself, read when the module loads: its preprocessor
-- lines, comments and export marks are stripped and the rest goes to ffi.cdef, so the binding
-- cannot drift from the library's API. Only plain LuaJIT (no LÖVE) is needed here.
--
--   local toonamp = require("toonamp").load{ root = "/path/to/the/repository" }
--   local world = toonamp.new_world()              -- freed by the garbage collector
--   local desc = toonamp.C.toonamp_default_object_desc()
--   ...
--   toonamp.check(toonamp.C.toonamp_world_step(world, 1 / 60), "step")
local ffi = require("ffi")

local M = {}

-- Where the shared library may be, after TOONAMP_LIBRARY and the system's search path: the
-- repository's usual build folders (the library lands in <build>/lib).
local BUILD_FOLDERS = { "build-shared", "build", "build-release", "build-debug" }

M.BUILD_HINT = "cmake -S . -B build-shared -DBUILD_SHARED_LIBS=ON -DTOONAMP_BUILD_ENGINE=OFF "
  .. "-DTOONAMP_BUILD_TESTS=OFF && cmake --build build-shared"

local function readable(path)
  local f = io.open(path, "rb")
  if f then f:close() end
  return f ~= nil
end

local function read_all(path)
  local f, err = io.open(path, "rb")
  if not f then return nil, err end
  local text = f:read("*a")
  f:close()
  return text
end

local function dirname(path)
  return path:match("^(.*)/[^/]*$") or "."
end

-- The header's C declarations, as ffi.cdef takes them (no preprocessor, no comments, no export
-- marks), and its numeric #define limits as a table (TOONAMP_MAX_TRAILS = 64, ...).
function M.declarations(header)
  local limits = {}
  for name, value in header:gmatch("\n#define%s+(TOONAMP_[%w_]+)%s+([%d%.eE%+%-]+)f?") do
    limits[name] = tonumber(value)
  end
  local text = header
    :gsub("/%*.-%*/", " ")                            -- block comments
    :gsub("//[^\n]*", "")                             -- line comments
    :gsub("#ifdef%s+__cplusplus.-#endif", "")         -- the extern "C" wrapper, both halves
    :gsub("\\\n", " ")                                -- continued preprocessor lines
    :gsub("\n%s*#[^\n]*", "\n")                       -- #include, #define, #ifndef, #endif ...
    :gsub("^%s*#[^\n]*", "")
    :gsub("TOONAMP_API", "")
  return text, limits
end

-- Finds the library: TOONAMP_LIBRARY (a path; set but unloadable is an error, never skipped),
-- then ffi.load("toonamp") (an installed libtoonamp.so on the search path), then the build
-- folders under `root`. Returns the library and the path it came from (nil when the system's
-- search found it), or nil and every reason it was not found.
local function find_library(root)
  local env = os.getenv("TOONAMP_LIBRARY")
  if env and env ~= "" then
    local ok, lib = pcall(ffi.load, env)
    if ok then return lib, env end
    return nil, { "TOONAMP_LIBRARY=" .. env .. ": " .. tostring(lib) }
  end
  local tried = {}
  local ok, lib = pcall(ffi.load, "toonamp")
  if ok then return lib, nil end
  tried[#tried + 1] = 'ffi.load("toonamp"): ' .. tostring(lib)
  if root then
    for _, folder in ipairs(BUILD_FOLDERS) do
      local path = root .. "/" .. folder .. "/lib/libtoonamp.so"
      if readable(path) then
        ok, lib = pcall(ffi.load, path)
        if ok then return lib, path end
        tried[#tried + 1] = path .. ": " .. tostring(lib)
      else
        tried[#tried + 1] = path .. ": no such file"
      end
    end
  end
  return nil, tried
end

-- The header that matches the library: TOONAMP_HEADER, then the include folder next to the
-- library's (an install prefix: <prefix>/lib/libtoonamp.so, <prefix>/include/toonamp), then the
-- repository's, then the system's.
local function find_header(root, library_path)
  local candidates = {}
  local env = os.getenv("TOONAMP_HEADER")
  if env and env ~= "" then candidates[#candidates + 1] = env end
  if library_path then
    candidates[#candidates + 1] = dirname(dirname(library_path)) .. "/include/toonamp/toonamp_c.h"
  end
  if root then candidates[#candidates + 1] = root .. "/plugin/include/toonamp/toonamp_c.h" end
  candidates[#candidates + 1] = "/usr/local/include/toonamp/toonamp_c.h"
  candidates[#candidates + 1] = "/usr/include/toonamp/toonamp_c.h"
  for _, path in ipairs(candidates) do
    if readable(path) then return path end
  end
  return nil, candidates
end

-- Loads the library and its declarations once. `options.root`: the repository (for its build
-- folders and header), may be nil. Returns the module (M.C is the library: every toonamp_
-- function and enumerator; M.limits the header's limits; M.version the library's version), or
-- nil and a message that says what was tried and how to build the library. Reads the header:
-- O(its size).
function M.load(options)
  if M.C then return M end
  local root = options and options.root
  local lib, where = find_library(root)
  if not lib then
    return nil, "toonamp: could not load libtoonamp.so:\n  " .. table.concat(where, "\n  ")
      .. "\nBuild the shared library from the repository's root, then run the game again:\n  "
      .. M.BUILD_HINT
      .. "\n(or point TOONAMP_LIBRARY at a libtoonamp.so, e.g. one installed with cmake --install)"
  end
  local header_path, candidates = find_header(root, where)
  if not header_path then
    return nil, "toonamp: found the library (" .. tostring(where or "toonamp")
      .. ") but not its header toonamp_c.h; tried:\n  " .. table.concat(candidates, "\n  ")
      .. "\nSet TOONAMP_HEADER to the path of toonamp/toonamp_c.h."
  end
  local header = assert(read_all(header_path))
  local text, limits = M.declarations(header)
  local ok, err = pcall(ffi.cdef, text)
  if not ok then
    return nil, "toonamp: " .. header_path .. ": LuaJIT could not read the declarations: " .. tostring(err)
  end
  M.C, M.limits = lib, limits
  M.library_path, M.header_path = where or 'ffi.load("toonamp")', header_path
  M.version = ffi.string(lib.toonamp_version())
  -- The installed header's version (version_config.h beside it) must be the library's: a
  -- different version may lay the structs out differently.
  local config = read_all(dirname(header_path) .. "/version_config.h")
  local expected = config and config:match('TOONAMP_VERSION_STRING%s+"([^"]+)"')
  if expected and expected ~= M.version then
    M.C = nil
    return nil, "toonamp: " .. header_path .. " is version " .. expected .. " but " .. M.library_path
      .. " is " .. M.version .. "; use the header installed with the library (TOONAMP_HEADER)"
  end
  return M
end

-- The companion library libtoonamp_io (BVH and glTF readers: toonamp_clip_load,
-- toonamp_character_load), after M.load: from the folder libtoonamp came from, else the system's
-- search path; its declarations from toonamp_io_c.h beside toonamp_c.h, else the repository's
-- (`options.root`). Returns the library (also M.IO), or nil and why. Reads the header once.
function M.load_io(options)
  if M.IO then return M.IO end
  if not M.C then return nil, "toonamp: load libtoonamp first (toonamp.load)" end
  local root = options and options.root
  local tried, lib = {}, nil
  local candidates = {}
  if M.library_path:find("/") then candidates[#candidates + 1] = dirname(M.library_path) .. "/libtoonamp_io.so" end
  candidates[#candidates + 1] = "toonamp_io"
  for _, name in ipairs(candidates) do
    local ok, loaded = pcall(ffi.load, name)
    if ok then lib = loaded; break end
    tried[#tried + 1] = name .. ": " .. tostring(loaded)
  end
  if not lib then return nil, "toonamp: could not load libtoonamp_io.so:\n  " .. table.concat(tried, "\n  ") end
  local headers = { dirname(M.header_path) .. "/toonamp_io_c.h" }
  if root then headers[#headers + 1] = root .. "/plugin/io/include/toonamp/toonamp_io_c.h" end
  local header_path
  for _, path in ipairs(headers) do
    if readable(path) then header_path = path; break end
  end
  if not header_path then return nil, "toonamp: no toonamp_io_c.h; tried:\n  " .. table.concat(headers, "\n  ") end
  local ok, err = pcall(ffi.cdef, (M.declarations(assert(read_all(header_path)))))
  if not ok then
    return nil, "toonamp: " .. header_path .. ": LuaJIT could not read the declarations: " .. tostring(err)
  end
  M.IO, M.io_header_path = lib, header_path
  return lib
end

-- Raises a Lua error naming `what` and the library's reason unless `result` is TOONAMP_OK.
function M.check(result, what)
  if result ~= M.C.TOONAMP_OK then
    error(string.format("toonamp: %s: %s (%s)", what, ffi.string(M.C.toonamp_last_error()),
      ffi.string(M.C.toonamp_result_name(result))), 2)
  end
end

-- A new world (settings: a toonamp_world_settings or nil for the defaults), destroyed when the
-- garbage collector frees the returned pointer. Allocates.
function M.new_world(settings)
  local out = ffi.new("toonamp_world*[1]")
  M.check(M.C.toonamp_world_create(settings, out), "create a world")
  return ffi.gc(out[0], M.C.toonamp_world_destroy)
end

-- A stroke's points as a C array (`points`: a Lua list of {x, y, width}) and the toonamp_stroke
-- over it. Keep the array referenced until the object is made (the library copies it then).
function M.stroke(points, colour)
  local array = ffi.new("toonamp_stroke_point[?]", #points)
  for i, p in ipairs(points) do
    array[i - 1].position.x, array[i - 1].position.y, array[i - 1].width = p[1], p[2], p[3] or 4
  end
  local stroke = M.C.toonamp_default_stroke()
  stroke.points, stroke.point_count = array, #points
  if colour then stroke.color.r, stroke.color.g, stroke.color.b, stroke.color.a = colour[1], colour[2], colour[3], colour[4] or 1 end
  return stroke, array
end

return M
