-- Pandoc filter: one Markdown source, two decks. A task's solution code is marked
--
--   ::: solution          the lecturer's deck only (the task's answer)
--   ::: idea              the students' deck only (the task's idea and pseudo-code)
--
-- and an image whose picture shows an answer names the students' picture beside it:
--
--   ![...](figures/lab01/tasks.png){student="figures/lab01/views.png"}
--
-- The deck's audience is chosen with `-M audience=lecturer` (the default) or
-- `-M audience=student`. The students' deck keeps no trace of a solution block.

local audience = "lecturer"

function Meta(meta)
  if meta.audience then audience = pandoc.utils.stringify(meta.audience) end
  if audience ~= "lecturer" and audience ~= "student" then
    error("audience.lua: audience is '" .. audience .. "'; expected lecturer or student")
  end
  meta.audience = nil
  return meta
end

-- The block without its audience class: its content, or the div when it has other classes
-- (`::: {.solution .small-code}` keeps .small-code).
local function unwrap(div, class)
  div.classes = div.classes:filter(function(c) return c ~= class end)
  if #div.classes == 0 and #div.attributes == 0 then return div.content end
  return div
end

function Div(div)
  if div.classes:includes("solution") then
    if audience == "student" then return {} end
    return unwrap(div, "solution")
  end
  if div.classes:includes("idea") then
    if audience == "lecturer" then return {} end
    return unwrap(div, "idea")
  end
end

function Image(img)
  local students = img.attributes["student"]
  if not students then return nil end
  img.attributes["student"] = nil
  if audience == "student" then img.src = students end
  return img
end

-- Meta first (it sets the audience), then the blocks.
return { { Meta = Meta }, { Div = Div, Image = Image } }
