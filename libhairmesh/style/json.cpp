// SPDX-License-Identifier: Apache-2.0
// Recursive-descent JSON reader with line/column positions (no third-party code).
#include "style/json.hpp"
#include "util/error.hpp"

#include <hairmesh/common.hpp>

#include <charconv>
#include <cmath>
#include <set>

namespace hairmesh {
namespace internal {

const JsonValue* JsonValue::find(const std::string& key) const
{
    for (const auto& m : members)
        if (m.first == key) return &m.second;
    return nullptr;
}

const char* JsonValue::typeName() const
{
    switch (type) {
    case Type::Null: return "null";
    case Type::Bool: return "a boolean";
    case Type::Number: return "a number";
    case Type::String: return "a string";
    case Type::Array: return "an array";
    case Type::Object: return "an object";
    }
    return "?";
}

namespace {

class Parser {
public:
    Parser(const std::string& text, const std::string& name, const ReadLimits& limits)
        : mText(text), mName(name), mLimits(limits)
    {
    }

    JsonValue document()
    {
        if (mText.size() > mLimits.maxTextBytes)
            internal::throwError(ErrorCode::Parse, mName, ": the text is ", mText.size(),
                                 " bytes, more than the limit of ", mLimits.maxTextBytes);
        skipSpace();
        JsonValue v = value(0);
        skipSpace();
        if (mPos < mText.size()) fail("unexpected text after the JSON value");
        return v;
    }

private:
    const std::string& mText;
    const std::string& mName;
    const ReadLimits& mLimits;
    uint64_t mValues = 0;
    std::size_t mPos = 0;
    int mLine = 1;
    std::size_t mLineStart = 0;

    [[noreturn]] void failAt(int line, int column, const std::string& msg) const
    {
        internal::throwError(ErrorCode::Parse, mName, ":", line, ":", column, ": ", msg);
    }
    [[noreturn]] void fail(const std::string& msg) const { failAt(mLine, column(), msg); }
    int column() const { return int(mPos - mLineStart) + 1; }
    bool atEnd() const { return mPos >= mText.size(); }
    char peek() const { return atEnd() ? '\0' : mText[mPos]; }

    void skipSpace()
    {
        while (!atEnd()) {
            char c = mText[mPos];
            if (c == '\n') {
                ++mPos;
                ++mLine;
                mLineStart = mPos;
            } else if (c == ' ' || c == '\t' || c == '\r')
                ++mPos;
            else if (c == '/' && mPos + 1 < mText.size() &&
                     (mText[mPos + 1] == '/' || mText[mPos + 1] == '*'))
                fail("comments are not allowed in JSON");
            else
                break;
        }
    }

    void expectWord(const char* w)
    {
        for (const char* p = w; *p; ++p, ++mPos)
            if (atEnd() || mText[mPos] != *p)
                fail(std::string("invalid literal (expected '") + w + "')");
    }

    JsonValue value(int depth)
    {
        if (uint32_t(depth) > mLimits.maxDepth)
            fail("nesting deeper than the limit of " + std::to_string(mLimits.maxDepth) +
                 " levels");
        if (++mValues > mLimits.maxValues)
            fail("more than the limit of " + std::to_string(mLimits.maxValues) + " values");
        JsonValue v;
        v.line = mLine;
        v.column = column();
        if (atEnd()) fail("unexpected end of the file (a value was expected)");
        char c = peek();
        if (c == '{')
            object(v, depth);
        else if (c == '[')
            array(v, depth);
        else if (c == '"') {
            v.type = JsonValue::Type::String;
            v.string = string();
        } else if (c == 't') {
            expectWord("true");
            v.type = JsonValue::Type::Bool;
            v.boolean = true;
        } else if (c == 'f') {
            expectWord("false");
            v.type = JsonValue::Type::Bool;
            v.boolean = false;
        } else if (c == 'n') {
            expectWord("null");
            v.type = JsonValue::Type::Null;
        } else if (c == '-' || (c >= '0' && c <= '9'))
            number(v);
        else
            fail(std::string("unexpected character '") + c + "' (a value was expected)");
        return v;
    }

    void object(JsonValue& v, int depth)
    {
        v.type = JsonValue::Type::Object;
        ++mPos;
        skipSpace();
        if (peek() == '}') {
            ++mPos;
            return;
        }
        std::set<std::string> seen;
        for (;;) {
            skipSpace();
            if (peek() != '"')
                fail(peek() == '}' ? "trailing comma before '}'"
                                   : "expected a key in double quotes");
            int kl = mLine, kc = column();
            std::string key = string();
            if (!seen.insert(key).second) failAt(kl, kc, "duplicate key \"" + key + "\"");
            skipSpace();
            if (peek() != ':') fail("expected ':' after the key \"" + key + "\"");
            ++mPos;
            skipSpace();
            v.members.emplace_back(key, value(depth + 1));
            skipSpace();
            if (peek() == ',') {
                ++mPos;
                continue;
            }
            if (peek() == '}') {
                ++mPos;
                return;
            }
            if (atEnd()) fail("unexpected end of the file (missing '}')");
            fail("expected ',' or '}' in the object");
        }
    }

    void array(JsonValue& v, int depth)
    {
        v.type = JsonValue::Type::Array;
        ++mPos;
        skipSpace();
        if (peek() == ']') {
            ++mPos;
            return;
        }
        for (;;) {
            skipSpace();
            if (peek() == ']') fail("trailing comma before ']'");
            v.items.push_back(value(depth + 1));
            skipSpace();
            if (peek() == ',') {
                ++mPos;
                continue;
            }
            if (peek() == ']') {
                ++mPos;
                return;
            }
            if (atEnd()) fail("unexpected end of the file (missing ']')");
            fail("expected ',' or ']' in the array");
        }
    }

    static void appendUtf8(std::string& s, uint32_t cp)
    {
        if (cp < 0x80)
            s += char(cp);
        else if (cp < 0x800) {
            s += char(0xC0 | (cp >> 6));
            s += char(0x80 | (cp & 0x3F));
        } else if (cp < 0x10000) {
            s += char(0xE0 | (cp >> 12));
            s += char(0x80 | ((cp >> 6) & 0x3F));
            s += char(0x80 | (cp & 0x3F));
        } else {
            s += char(0xF0 | (cp >> 18));
            s += char(0x80 | ((cp >> 12) & 0x3F));
            s += char(0x80 | ((cp >> 6) & 0x3F));
            s += char(0x80 | (cp & 0x3F));
        }
    }

    uint32_t hex4()
    {
        uint32_t cp = 0;
        for (int i = 0; i < 4; ++i, ++mPos) {
            char h = peek();
            cp <<= 4;
            if (h >= '0' && h <= '9')
                cp |= uint32_t(h - '0');
            else if (h >= 'a' && h <= 'f')
                cp |= uint32_t(h - 'a' + 10);
            else if (h >= 'A' && h <= 'F')
                cp |= uint32_t(h - 'A' + 10);
            else
                fail("invalid \\u escape (four hex digits expected)");
        }
        return cp;
    }

    std::string string()
    {
        std::string s;
        ++mPos;  // opening quote
        for (;;) {
            if (atEnd()) fail("unterminated string");
            char c = mText[mPos];
            if (c == '"') {
                ++mPos;
                return s;
            }
            if (c == '\n') fail("unterminated string (a line break inside a string)");
            if (static_cast<unsigned char>(c) < 0x20) fail("control character inside a string");
            if (c != '\\') {
                s += c;
                ++mPos;
                continue;
            }
            ++mPos;
            char e = peek();
            ++mPos;
            switch (e) {
            case '"': s += '"'; break;
            case '\\': s += '\\'; break;
            case '/': s += '/'; break;
            case 'b': s += '\b'; break;
            case 'f': s += '\f'; break;
            case 'n': s += '\n'; break;
            case 'r': s += '\r'; break;
            case 't': s += '\t'; break;
            case 'u': {
                uint32_t cp = hex4();
                if (cp >= 0xD800 && cp < 0xDC00) {
                    if (peek() != '\\' || mPos + 1 >= mText.size() || mText[mPos + 1] != 'u')
                        fail("unpaired surrogate in a \\u escape");
                    mPos += 2;
                    uint32_t lo = hex4();
                    if (lo < 0xDC00 || lo >= 0xE000) fail("unpaired surrogate in a \\u escape");
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                } else if (cp >= 0xDC00 && cp < 0xE000) {
                    fail("unpaired surrogate in a \\u escape");
                }
                appendUtf8(s, cp);
                break;
            }
            default: --mPos; fail("invalid escape in a string");
            }
        }
    }

    void number(JsonValue& v)
    {
        const std::size_t start = mPos;
        bool integral = true;
        if (peek() == '-') ++mPos;
        if (peek() == '0') {
            ++mPos;
            if (peek() >= '0' && peek() <= '9') fail("leading zeros are not allowed in numbers");
        } else if (peek() >= '1' && peek() <= '9') {
            while (peek() >= '0' && peek() <= '9') ++mPos;
        } else {
            fail("invalid number");
        }
        if (peek() == '.') {
            integral = false;
            ++mPos;
            if (!(peek() >= '0' && peek() <= '9')) fail("invalid number (a digit must follow '.')");
            while (peek() >= '0' && peek() <= '9') ++mPos;
        }
        if (peek() == 'e' || peek() == 'E') {
            integral = false;
            ++mPos;
            if (peek() == '+' || peek() == '-') ++mPos;
            if (!(peek() >= '0' && peek() <= '9'))
                fail("invalid number (a digit must follow the exponent)");
            while (peek() >= '0' && peek() <= '9') ++mPos;
        }
        double d = 0.0;
        auto r = std::from_chars(mText.data() + start, mText.data() + mPos, d);
        if (r.ec != std::errc() || !std::isfinite(d)) {
            mPos = start;
            fail("number out of range");
        }
        v.type = JsonValue::Type::Number;
        v.number = d;
        v.integral = integral;
    }
};

}  // namespace

JsonValue parseJson(const std::string& text, const std::string& name, const ReadLimits& limits)
{
    return Parser(text, name, limits).document();
}

}  // namespace internal
}  // namespace hairmesh
