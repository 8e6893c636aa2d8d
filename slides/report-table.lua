-- Pandoc filter: puts a table from a lab's Markdown report into a slide, so the numbers on the
-- slide are the ones the lab program just measured (slides/build.sh regenerates the reports).
--
--   ::: {.report-table file="figures/lab01/lab01_report.md" section="Float precision far from the origin"
--        rows="opScale;non-uniform" cols="case;not-a-bound samples"}
--   :::
--
-- file     the report, relative to the deck
-- section  the heading the table sits under (its first table is taken)
-- rows     optional: keep only the rows whose first cell contains one of these texts
--          (separated by ";")
-- cols     optional: keep only these columns, by header text or 1-based number (";" between)

local stringify = pandoc.utils.stringify

local function missing(msg)
  io.stderr:write("report-table: " .. msg .. "\n")
  return pandoc.Para({ pandoc.Strong({ pandoc.Str("[missing table: " .. msg .. "]") }) })
end

local function read_file(path)
  local f = io.open(path, "r")
  if not f then return nil end
  local text = f:read("a")
  f:close()
  return text
end

local function first_table_under(doc, section)
  local found = false
  for _, block in ipairs(doc.blocks) do
    if block.t == "Header" then
      if found then return nil end
      found = stringify(block) == section
    elseif found and block.t == "Table" then
      return block
    end
  end
  return nil
end

local function pick(list, cols)
  if not cols then return list end
  local out = {}
  for _, c in ipairs(cols) do out[#out + 1] = list[c] end
  return out
end

function Div(div)
  if not div.classes:includes("report-table") then return nil end
  local file, section = div.attributes["file"], div.attributes["section"]
  if not file or not section then return missing("needs file= and section=") end
  local text = read_file(file)
  if not text then return missing(file .. " not found (run slides/build.sh)") end
  -- markdown-smart: keep quotes as the report writes them, so column names match the deck's
  local table = first_table_under(pandoc.read(text, "markdown-smart"), section)
  if not table then return missing("no table under '" .. section .. "' in " .. file) end

  local simple = pandoc.utils.to_simple_table(table)
  local cols = nil
  if div.attributes["cols"] then
    cols = {}
    for want in div.attributes["cols"]:gmatch("[^;]+") do
      local index = tonumber(want)
      for i, h in ipairs(simple.headers) do
        if stringify(h) == want then index = i end
      end
      if not index or not simple.headers[index] then
        return missing("no column '" .. want .. "' under '" .. section .. "' in " .. file)
      end
      cols[#cols + 1] = index
    end
  end
  local want = nil
  if div.attributes["rows"] then
    want = {}
    for w in div.attributes["rows"]:gmatch("[^;]+") do want[#want + 1] = w end
  end
  local function wanted(row)
    if not want then return true end
    local first = stringify(row[1])
    for _, w in ipairs(want) do
      if first:find(w, 1, true) then return true end
    end
    return false
  end
  local rows = {}
  for _, row in ipairs(simple.rows) do
    if wanted(row) then rows[#rows + 1] = pick(row, cols) end
  end
  simple.rows = rows
  simple.headers = pick(simple.headers, cols)
  simple.aligns = pick(simple.aligns, cols)
  simple.widths = pick(simple.widths, cols)
  -- No fixed column widths (pandoc sets them for long cells): the columns fit their text.
  for i = 1, #simple.widths do simple.widths[i] = 0 end
  return pandoc.Div({ pandoc.utils.from_simple_table(simple) }, div.attr)
end
